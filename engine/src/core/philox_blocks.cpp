// Philox4x64-10 blocks in vector lanes (philox_blocks.h).
#include "core/philox_blocks.h"

#include "core/simd_dispatch.h"

#if MCB_HAVE_AVX2_VARIANTS
#include <immintrin.h>
#endif

// GCC 12's AVX-512 intrinsics pass _mm512_undefined_epi32() as the unused merge source, which
// -Wuninitialized and -Wmaybe-uninitialized report as "(may be) used uninitialized" (GCC PR
// 105593, fixed in 13).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace mcb::simd {

void PhiloxBlocksBaseline(std::uint64_t c0, std::uint64_t c1, std::uint64_t c2, std::uint64_t c3,
                          std::uint64_t k0, std::uint64_t k1, std::uint64_t* out,
                          std::size_t count) {
  for (std::size_t j = 0; j < count; ++j) philox::Block(c0 + j, c1, c2, c3, k0, k1, out + 4 * j);
}

#if MCB_HAVE_AVX2_VARIANTS
namespace {

// hi:lo = a * m per 64-bit lane, m = m_hi 2^32 + m_lo, from the four 32 x 32 -> 64 partial
// products: hi = a_hi m_hi + (a_lo m_hi) >> 32 + (a_hi m_lo) >> 32 + the carry out of the middle
// column; lo by vpmullq.
MCB_TARGET_AVX512 inline void MulWide8(__m512i a, __m512i m, __m512i m_hi, __m512i* hi,
                                       __m512i* lo) {
  const __m512i mask = _mm512_set1_epi64(0xFFFFFFFF);
  const __m512i a_hi = _mm512_srli_epi64(a, 32);
  const __m512i p0 = _mm512_mul_epu32(a, m), p1 = _mm512_mul_epu32(a, m_hi),
                p2 = _mm512_mul_epu32(a_hi, m), p3 = _mm512_mul_epu32(a_hi, m_hi);
  const __m512i mid =
      _mm512_add_epi64(_mm512_add_epi64(_mm512_srli_epi64(p0, 32), _mm512_and_si512(p1, mask)),
                       _mm512_and_si512(p2, mask));
  *hi = _mm512_add_epi64(_mm512_add_epi64(p3, _mm512_srli_epi64(p1, 32)),
                         _mm512_add_epi64(_mm512_srli_epi64(p2, 32), _mm512_srli_epi64(mid, 32)));
  *lo = _mm512_mullo_epi64(a, m);
}

std::int64_t AsSigned(std::uint64_t v) { return static_cast<std::int64_t>(v); }

// 8 kGroups blocks from counter c0 into out: kGroups independent groups of 8 lanes,
// interleaved round by round (a round is a chain of dependent multiplies and adds, which one
// group alone would wait on).
template <std::size_t kGroups>
MCB_TARGET_AVX512 inline void Avx512Groups(std::uint64_t c0, std::uint64_t c1, std::uint64_t c2,
                                           std::uint64_t c3, std::uint64_t k0, std::uint64_t k1,
                                           std::uint64_t* out) {
  const __m512i m0 = _mm512_set1_epi64(AsSigned(philox::kM0)),
                m0_hi = _mm512_set1_epi64(AsSigned(philox::kM0 >> 32)),
                m1 = _mm512_set1_epi64(AsSigned(philox::kM1)),
                m1_hi = _mm512_set1_epi64(AsSigned(philox::kM1 >> 32));
  const __m512i lane = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
  __m512i x0[kGroups], x1[kGroups], x2[kGroups], x3[kGroups];
  for (std::size_t g = 0; g < kGroups; ++g) {
    x0[g] = _mm512_add_epi64(_mm512_set1_epi64(AsSigned(c0 + 8 * g)), lane);
    x1[g] = _mm512_set1_epi64(AsSigned(c1));
    x2[g] = _mm512_set1_epi64(AsSigned(c2));
    x3[g] = _mm512_set1_epi64(AsSigned(c3));
  }
  for (int round = 0; round < 10; ++round) {
    const __m512i key0 = _mm512_set1_epi64(AsSigned(k0)), key1 = _mm512_set1_epi64(AsSigned(k1));
    for (std::size_t g = 0; g < kGroups; ++g) {
      __m512i hi0, lo0, hi1, lo1;
      MulWide8(x0[g], m0, m0_hi, &hi0, &lo0);
      MulWide8(x2[g], m1, m1_hi, &hi1, &lo1);
      x0[g] = _mm512_xor_si512(_mm512_xor_si512(hi1, x1[g]), key0);
      x1[g] = lo1;
      x2[g] = _mm512_xor_si512(_mm512_xor_si512(hi0, x3[g]), key1);
      x3[g] = lo0;
    }
    k0 += philox::kW0;
    k1 += philox::kW1;
  }
  // Transpose indices (_mm512_permutex2var_epi64: 0-7 the first source, 8-15 the second).
  const __m512i pair_lo = _mm512_set_epi64(11, 10, 3, 2, 9, 8, 1, 0);
  const __m512i pair_hi = _mm512_set_epi64(15, 14, 7, 6, 13, 12, 5, 4);
  const __m512i half_lo = _mm512_set_epi64(11, 10, 9, 8, 3, 2, 1, 0);
  const __m512i half_hi = _mm512_set_epi64(15, 14, 13, 12, 7, 6, 5, 4);
  for (std::size_t g = 0; g < kGroups; ++g) {
    // Lane l holds block 8 g + l. a: (x0, x1) of the even blocks per 128-bit lane, b: of the odd
    // ones, c and d: (x2, x3) likewise; then blocks 2i and 2i + 1 from 128-bit lane i.
    const __m512i a = _mm512_unpacklo_epi64(x0[g], x1[g]), b = _mm512_unpackhi_epi64(x0[g], x1[g]),
                  c = _mm512_unpacklo_epi64(x2[g], x3[g]), d = _mm512_unpackhi_epi64(x2[g], x3[g]);
    const __m512i ac_lo = _mm512_permutex2var_epi64(a, pair_lo, c),
                  bd_lo = _mm512_permutex2var_epi64(b, pair_lo, d),
                  ac_hi = _mm512_permutex2var_epi64(a, pair_hi, c),
                  bd_hi = _mm512_permutex2var_epi64(b, pair_hi, d);
    std::uint64_t* o = out + 32 * g;
    _mm512_storeu_si512(o + 0, _mm512_permutex2var_epi64(ac_lo, half_lo, bd_lo));
    _mm512_storeu_si512(o + 8, _mm512_permutex2var_epi64(ac_lo, half_hi, bd_lo));
    _mm512_storeu_si512(o + 16, _mm512_permutex2var_epi64(ac_hi, half_lo, bd_hi));
    _mm512_storeu_si512(o + 24, _mm512_permutex2var_epi64(ac_hi, half_hi, bd_hi));
  }
}

}  // namespace

// AVX2 has no 64-bit multiply: assembled from 32-bit ones it took more instructions, and twice
// the time per word, than the scalar 64 x 64 -> 128 multiplies (measured on the development
// CPU), so the AVX2 variant is the scalar loop.
void PhiloxBlocksAvx2(std::uint64_t c0, std::uint64_t c1, std::uint64_t c2, std::uint64_t c3,
                      std::uint64_t k0, std::uint64_t k1, std::uint64_t* out, std::size_t count) {
  PhiloxBlocksBaseline(c0, c1, c2, c3, k0, k1, out, count);
}

MCB_TARGET_AVX512 void PhiloxBlocksAvx512(std::uint64_t c0, std::uint64_t c1, std::uint64_t c2,
                                          std::uint64_t c3, std::uint64_t k0, std::uint64_t k1,
                                          std::uint64_t* out, std::size_t count) {
  std::size_t j = 0;
  for (; j + 32 <= count; j += 32) Avx512Groups<4>(c0 + j, c1, c2, c3, k0, k1, out + 4 * j);
  for (; j + 8 <= count; j += 8) Avx512Groups<1>(c0 + j, c1, c2, c3, k0, k1, out + 4 * j);
  PhiloxBlocksBaseline(c0 + j, c1, c2, c3, k0, k1, out + 4 * j, count - j);
}
#else
void PhiloxBlocksAvx2(std::uint64_t c0, std::uint64_t c1, std::uint64_t c2, std::uint64_t c3,
                      std::uint64_t k0, std::uint64_t k1, std::uint64_t* out, std::size_t count) {
  PhiloxBlocksBaseline(c0, c1, c2, c3, k0, k1, out, count);
}
void PhiloxBlocksAvx512(std::uint64_t c0, std::uint64_t c1, std::uint64_t c2, std::uint64_t c3,
                        std::uint64_t k0, std::uint64_t k1, std::uint64_t* out, std::size_t count) {
  PhiloxBlocksBaseline(c0, c1, c2, c3, k0, k1, out, count);
}
#endif

}  // namespace mcb::simd
