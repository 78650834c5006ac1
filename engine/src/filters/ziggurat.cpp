// Standard normals by the ziggurat method: Doornik, "An improved ziggurat method to generate
// normal random samples" (2005), ZIGNOR (128 blocks, separate bits for the block and the value),
// built on Marsaglia & Tsang, "The ziggurat method for generating random variables", J. Stat.
// Software 5(8), 2000; the tail by Marsaglia's method (ibid., Sec. 3).
//
// In bulk: one candidate per 32-bit half word for a whole chunk (Rng::FillU64), accepted when it
// falls inside its block's rectangle (~99% of candidates; a branch-free, vectorisable loop),
// then each rejected candidate is finished in index order by the sequential algorithm (wedge or
// tail test, further candidates) from the stream that follows the chunk. Every output is thereby
// one exact ziggurat draw, each random word is used once, and the output is a function of the
// stream state and n only.
#include <immintrin.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "filters/simd_kernels.h"
#include "mcb/filters/fast_math.h"

namespace mcb {
namespace {

constexpr int kBlocks = 128;
constexpr double kR = 3.442619855899;       // start of the tail
constexpr double kV = 9.91256303526217e-3;  // area of each block

struct ZigguratTables {
  std::array<double, kBlocks + 1> x;  // block i spans |value| < x[i]; x[0] = V / f(R)
  std::array<double, kBlocks> ratio;  // x[i + 1] / x[i]: the rectangle of block i
  std::array<double, kBlocks + 1> f;  // exp(-x[i]^2 / 2)
  ZigguratTables() {
    double fi = std::exp(-0.5 * kR * kR);
    x[0] = kV / fi;
    x[1] = kR;
    x[kBlocks] = 0.0;
    for (std::size_t i = 2; i < kBlocks; ++i) {
      x[i] = std::sqrt(-2.0 * std::log(kV / x[i - 1] + fi));
      fi = std::exp(-0.5 * x[i] * x[i]);
    }
    for (std::size_t i = 0; i < kBlocks; ++i) ratio[i] = x[i + 1] / x[i];
    for (std::size_t i = 0; i <= kBlocks; ++i) f[i] = std::exp(-0.5 * x[i] * x[i]);
  }
};

const ZigguratTables& Tables() {
  static const ZigguratTables tables;  // constant after first use (thread-safe init)
  return tables;
}

// A candidate from 32 random bits: the low 7 bits pick the block, the top 24 give u in [-1, 1)
// (resolution 2^-23, far below any noise scale the filter uses); bit 7 is unused.
MCB_KERNEL_INLINE double CandidateU(std::uint32_t bits) {
  return static_cast<double>(static_cast<std::int32_t>(bits >> 8)) * 0x1p-23 - 1.0;
}

// out[k] = u x[i] of candidate k, and the indices of the candidates outside their block's
// rectangle appended to rejected[] in increasing order; returns how many. Candidates 2j and
// 2j + 1 are the low and high halves of words[j].
MCB_KERNEL_INLINE std::size_t CandidatesScalar(const std::uint64_t* words, std::size_t begin,
                                               std::size_t n, const ZigguratTables& t,
                                               double* out, std::uint32_t* rejected) {
  std::size_t count = 0;
  for (std::size_t k = begin; k < n; ++k) {
    const auto bits = static_cast<std::uint32_t>(words[k / 2] >> (32 * (k % 2)));
    const double u = CandidateU(bits);
    const std::uint32_t i = bits & 0x7F;
    out[k] = u * t.x[i];
    rejected[count] = static_cast<std::uint32_t>(k);  // kept only when outside (branch-free)
    count += std::abs(u) < t.ratio[i] ? 0 : 1;
  }
  return count;
}

double Tail(Rng& rng, bool negative) {
  double x, y;
  do {
    x = std::log(rng.UniformOpenZero()) / kR;
    y = std::log(rng.UniformOpenZero());
  } while (-2.0 * y < x * x);
  return negative ? x - kR : kR - x;
}

// The sequential ziggurat from a candidate that missed its rectangle: the base block's tail,
// the wedge test (f(x[i + 1]) + U (f(x[i]) - f(x[i + 1])) < f(x), Doornik's form), and on
// rejection fresh candidates (the low half of the next word) until one is accepted.
double FinishRejected(Rng& rng, const ZigguratTables& t, std::uint32_t bits) {
  for (;;) {
    const double u = CandidateU(bits);
    const std::uint32_t i = bits & 0x7F;
    if (std::abs(u) < t.ratio[i]) return u * t.x[i];
    if (i == 0) return Tail(rng, u < 0.0);
    const double x = u * t.x[i];
    if (t.f[i + 1] + rng.Uniform() * (t.f[i] - t.f[i + 1]) < std::exp(-0.5 * x * x)) return x;
    bits = static_cast<std::uint32_t>(rng.NextU64());
  }
}

}  // namespace

namespace simd {

std::size_t ZigguratCandidatesBaseline(const std::uint64_t* words, std::size_t n, double* out,
                                       std::uint32_t* rejected) {
  return CandidatesScalar(words, 0, n, Tables(), out, rejected);
}

#if MCB_HAVE_AVX2_VARIANTS
// The same operations 4 candidates at a time (GCC 12 does not vectorise the table lookups, which
// need gathers, so this variant is written with intrinsics): int32 -> double conversion, exact
// scaling, one multiply, one compare.
MCB_TARGET_AVX2 std::size_t ZigguratCandidatesAvx2(const std::uint64_t* words, std::size_t n,
                                                   double* out, std::uint32_t* rejected) {
  const ZigguratTables& t = Tables();
  const __m256d scale = _mm256_set1_pd(0x1p-23), one = _mm256_set1_pd(1.0);
  const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7FFFFFFFFFFFFFFF));
  const __m256d zero = _mm256_setzero_pd();
  const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
  const __m128i block_mask = _mm_set1_epi32(0x7F);
  std::size_t count = 0;
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) {  // 4 candidates = 2 words, in memory order lo, hi, lo, hi
    const __m128i bits = _mm_loadu_si128(reinterpret_cast<const __m128i*>(words + k / 2));
    const __m128i block = _mm_and_si128(bits, block_mask);
    const __m256d u = _mm256_sub_pd(
        _mm256_mul_pd(_mm256_cvtepi32_pd(_mm_srli_epi32(bits, 8)), scale), one);
    // The masked form with every lane on (the unmasked intrinsic reads an undefined register,
    // which GCC 12 reports under -Wmaybe-uninitialized).
    const __m256d xi = _mm256_mask_i32gather_pd(zero, t.x.data(), block, all, 8);
    const __m256d ri = _mm256_mask_i32gather_pd(zero, t.ratio.data(), block, all, 8);
    _mm256_storeu_pd(out + k, _mm256_mul_pd(u, xi));
    const int inside = _mm256_movemask_pd(
        _mm256_cmp_pd(_mm256_and_pd(u, abs_mask), ri, _CMP_LT_OQ));
    if (inside != 0xF) {  // ~5% of groups
      for (int b = 0; b < 4; ++b)
        if (((inside >> b) & 1) == 0) rejected[count++] = static_cast<std::uint32_t>(k) + b;
    }
  }
  return count + CandidatesScalar(words, k, n, t, out, rejected + count);
}
#else
std::size_t ZigguratCandidatesAvx2(const std::uint64_t* words, std::size_t n, double* out,
                                   std::uint32_t* rejected) {
  return ZigguratCandidatesBaseline(words, n, out, rejected);
}
#endif

}  // namespace simd

void FillStandardNormal(Rng& rng, double* out, std::size_t n) {
  const ZigguratTables& t = Tables();
  constexpr std::size_t kChunk = 512;  // candidates per bulk fill (a 2 KiB buffer of words)
  std::uint64_t words[kChunk / 2];
  std::uint32_t rejected[kChunk];
  for (std::size_t begin = 0; begin < n; begin += kChunk) {
    const std::size_t m = std::min(kChunk, n - begin);
    rng.FillU64(words, (m + 1) / 2);  // an odd m leaves the last high half unused
    double* chunk = out + begin;
    const std::size_t count = simd::Dispatch(simd::ZigguratCandidatesBaseline,
                                             simd::ZigguratCandidatesAvx2, words, m, chunk, rejected);
    for (std::size_t r = 0; r < count; ++r) {
      const std::uint32_t k = rejected[r];
      chunk[k] = FinishRejected(rng, t, static_cast<std::uint32_t>(words[k / 2] >> (32 * (k % 2))));
    }
  }
}

}  // namespace mcb
