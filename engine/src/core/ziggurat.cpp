// Standard normals by the ziggurat method: Doornik, "An improved ziggurat method to generate
// normal random samples" (2005), ZIGNOR (separate bits for the block and the value), with the
// 256 blocks of Marsaglia & Tsang, "The ziggurat method for generating random variables", J.
// Stat. Software 5(8), 2000 (their r and v); the tail by Marsaglia's method (ibid., Sec. 3).
// 256 blocks instead of ZIGNOR's 128: 98.5% of candidates fall in their block's rectangle
// instead of 97.2%, so half as many take the sequential path (the 8th bit was unused before).
//
// In bulk: one candidate per 32-bit half word for a whole chunk (Rng::FillU64), accepted when it
// falls inside its block's rectangle (~98.5% of candidates; a branch-free, vectorisable loop),
// then each rejected candidate is finished in index order by the sequential algorithm (wedge or
// tail test, further candidates) from the stream that follows the chunk. Every output is thereby
// one exact ziggurat draw, each random word is used once, and the output is a function of the
// stream state and n only.
#include <immintrin.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "core/ziggurat_kernels.h"
#include "mcb/core/ziggurat.h"

// GCC 12's AVX-512 intrinsics (the 256 -> 512-bit cast, the inserts) pass an undefined register
// as the unused source, which -Wuninitialized and -Wmaybe-uninitialized report as "(may be) used
// uninitialized" (GCC PR 105593, fixed in 13), as in philox_blocks.cpp.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace mcb {
namespace {

constexpr int kBlocks = 256;
constexpr double kR = 3.6541528853610088;  // start of the tail
constexpr double kV = 4.92867323399e-3;    // area of each block

struct ZigguratTables {
  std::array<double, kBlocks + 1> x;  // block i spans |value| < x[i]; x[0] = V / f(R)
  std::array<double, kBlocks> ratio;  // x[i + 1] / x[i]: the rectangle of block i
  // {x[i], ratio[i]} side by side, for the vector kernels: one 16-byte load per candidate.
  struct alignas(16) Rectangle {
    double x, ratio;
  };
  std::array<Rectangle, kBlocks> rect;
  std::array<double, kBlocks + 1> f;  // exp(-x[i]^2 / 2)
  // Wedge squeeze (the wedge of block i >= 1 lies over x[i + 1] <= |x| <= x[i]): the slopes of
  // the chord and of the tangent at x[i], and whether f is convex there (x[i + 1] >= 1), concave
  // (x[i] <= 1) or neither.
  std::array<double, kBlocks> chord_slope, tangent_slope;
  std::array<int, kBlocks> curvature;  // +1 convex, -1 concave, 0 the block around x = 1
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
    for (std::size_t i = 0; i < kBlocks; ++i) rect[i] = {x[i], ratio[i]};
    for (std::size_t i = 0; i <= kBlocks; ++i) f[i] = std::exp(-0.5 * x[i] * x[i]);
    for (std::size_t i = 1; i < kBlocks; ++i) {
      chord_slope[i] = (f[i] - f[i + 1]) / (x[i] - x[i + 1]);
      tangent_slope[i] = -x[i] * f[i];
      curvature[i] = x[i + 1] >= 1.0 ? 1 : (x[i] <= 1.0 ? -1 : 0);
    }
    chord_slope[0] = tangent_slope[0] = 0.0;
    curvature[0] = 0;
  }
};

const ZigguratTables& Tables() {
  static const ZigguratTables tables;  // constant after first use (thread-safe init)
  return tables;
}

// A candidate from 32 random bits: the low 8 bits pick the block, the top 24 give u in [-1, 1)
// (resolution 2^-23, far below any noise scale the filter uses).
MCB_KERNEL_INLINE double CandidateU(std::uint32_t bits) {
  return static_cast<double>(static_cast<std::int32_t>(bits >> 8)) * 0x1p-23 - 1.0;
}

// out[k] = u x[i] of candidate k, and the indices of the candidates outside their block's
// rectangle appended to rejected[] in increasing order; returns how many. Candidates 2j and
// 2j + 1 are the low and high halves of words[j].
MCB_KERNEL_INLINE std::size_t CandidatesScalar(const std::uint64_t* words, std::size_t begin,
                                               std::size_t n, const ZigguratTables& t, double* out,
                                               std::uint32_t* rejected) {
  std::size_t count = 0;
  for (std::size_t k = begin; k < n; ++k) {
    const auto bits = static_cast<std::uint32_t>(words[k / 2] >> (32 * (k % 2)));
    const double u = CandidateU(bits);
    const std::uint32_t i = bits & 0xFF;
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

// Decides the wedge test y < f(ax) without exp where the line bounds of f settle it: on a convex
// stretch f lies below the chord and above the tangent at x[i], on a concave one the reverse.
// +1: accept, -1: reject, 0: too close to call (within 1e-12, far above the bounds' rounding
// error), use exp. The decision always equals the exact test's, so the draws do not change.
int WedgeSqueeze(const ZigguratTables& t, std::uint32_t i, double ax, double y) {
  constexpr double kMargin = 1e-12;
  const double chord = t.f[i + 1] + t.chord_slope[i] * (ax - t.x[i + 1]);
  const double tangent = t.f[i] + t.tangent_slope[i] * (ax - t.x[i]);
  if (t.curvature[i] > 0) {
    if (y >= chord + kMargin) return -1;
    if (y < tangent - kMargin) return 1;
  } else if (t.curvature[i] < 0) {
    if (y < chord - kMargin) return 1;
    if (y >= tangent + kMargin) return -1;
  }
  return 0;
}

// The sequential ziggurat from a candidate that missed its rectangle: the base block's tail,
// the wedge test (f(x[i + 1]) + U (f(x[i]) - f(x[i + 1])) < f(x), Doornik's form; mostly settled
// by WedgeSqueeze), and on rejection fresh candidates (the low half of the next word) until one is
// accepted.
double FinishRejected(Rng& rng, const ZigguratTables& t, std::uint32_t bits) {
  for (;;) {
    const double u = CandidateU(bits);
    const std::uint32_t i = bits & 0xFF;
    if (std::abs(u) < t.ratio[i]) return u * t.x[i];
    if (i == 0) return Tail(rng, u < 0.0);
    const double x = u * t.x[i];
    const double y = t.f[i + 1] + rng.Uniform() * (t.f[i] - t.f[i + 1]);
    const int squeeze = WedgeSqueeze(t, i, std::abs(x), y);
    if (squeeze > 0 || (squeeze == 0 && y < std::exp(-0.5 * x * x))) return x;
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
// A group's rejected lanes, compressed: for the mask m of the lanes outside their rectangle (bit
// b: lane b), lane[m] lists those lanes in increasing order (the rest padding) and count[m] how
// many. The vector loops add the group's first index and store all four (or eight) entries at
// rejected + count: only the first count[m] are kept, the rest are overwritten or unused (there
// is room: count <= k and k + group <= n).
struct RejectedLanes {
  alignas(16) std::uint32_t lane[16][4] = {};
  std::uint32_t count[16] = {};
  constexpr RejectedLanes() {
    for (unsigned m = 0; m < 16; ++m)
      for (unsigned b = 0; b < 4; ++b)
        if ((m >> b) & 1U) lane[m][count[m]++] = b;
  }
};
constexpr RejectedLanes kRejectedLanes;

// Block i's {x, ratio} pair in one 16-byte load.
MCB_TARGET_AVX2 inline __m128d RectanglePair(const ZigguratTables& t, std::size_t i) {
  return _mm_load_pd(&t.rect[i].x);
}

// The same operations 4 candidates at a time, written with intrinsics because GCC 12 does not
// vectorise the table lookups: int32 -> double conversion, exact scaling, one multiply, one
// compare. The lookups load each candidate's {x, ratio} pair (16 bytes; vgatherdpd was half as
// fast as scalar loads on the dev machine's CPU) and unpack the pairs of candidates 0, 2 and
// 1, 3 into x and ratio in candidate order: the same values as four scalar loads each.
MCB_TARGET_AVX2 std::size_t ZigguratCandidatesAvx2(const std::uint64_t* words, std::size_t n,
                                                   double* out, std::uint32_t* rejected) {
  const ZigguratTables& t = Tables();
  const __m256d scale = _mm256_set1_pd(0x1p-23), one = _mm256_set1_pd(1.0);
  const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7FFFFFFFFFFFFFFF));
  std::size_t count = 0;
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) {  // 4 candidates = 2 words, in memory order lo, hi, lo, hi
    const std::uint64_t w0 = words[k / 2], w1 = words[k / 2 + 1];
    const __m128i bits = _mm_set_epi64x(static_cast<long long>(w1), static_cast<long long>(w0));
    const std::size_t i0 = w0 & 0xFF, i1 = (w0 >> 32) & 0xFF, i2 = w1 & 0xFF,
                      i3 = (w1 >> 32) & 0xFF;
    const __m256d u =
        _mm256_sub_pd(_mm256_mul_pd(_mm256_cvtepi32_pd(_mm_srli_epi32(bits, 8)), scale), one);
    // {x, ratio} of candidates 0 and 2 (low 128 bits first), of 1 and 3.
    const __m256d even = _mm256_set_m128d(RectanglePair(t, i2), RectanglePair(t, i0));
    const __m256d odd = _mm256_set_m128d(RectanglePair(t, i3), RectanglePair(t, i1));
    const __m256d xi = _mm256_unpacklo_pd(even, odd);  // x of 0, 1, 2, 3
    const __m256d ri = _mm256_unpackhi_pd(even, odd);  // ratio of 0, 1, 2, 3
    _mm256_storeu_pd(out + k, _mm256_mul_pd(u, xi));
    const auto outside = static_cast<unsigned>(
        _mm256_movemask_pd(_mm256_cmp_pd(_mm256_and_pd(u, abs_mask), ri, _CMP_LT_OQ)) ^ 0xF);
    // Branch-free (~6% of groups reject): the rejected lanes' indices in order, as the scalar
    // loop appends them.
    const __m128i lanes =
        _mm_load_si128(reinterpret_cast<const __m128i*>(kRejectedLanes.lane[outside]));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(rejected + count),
                     _mm_add_epi32(lanes, _mm_set1_epi32(static_cast<int>(k))));
    count += kRejectedLanes.count[outside];
  }
  return count + CandidatesScalar(words, k, n, t, out, rejected + count);
}

// _mm512_cvtepi32_pd through its zero-masked form: the same conversion, but GCC 12 warns that
// the plain form's undefined pass-through register "may be used uninitialized".
MCB_TARGET_AVX512 inline __m512d Int32ToDouble8(__m256i v) {
  return _mm512_maskz_cvtepi32_pd(0xFF, v);
}

// The {x, ratio} pairs of four blocks, a, b, c, d from the lowest 128 bits up.
MCB_TARGET_AVX512 inline __m512d RectanglePairs4(const ZigguratTables& t, std::size_t a,
                                                 std::size_t b, std::size_t c, std::size_t d) {
  const __m256d low = _mm256_set_m128d(RectanglePair(t, b), RectanglePair(t, a));
  const __m256d high = _mm256_set_m128d(RectanglePair(t, d), RectanglePair(t, c));
  return _mm512_insertf64x4(_mm512_castpd256_pd512(low), high, 1);
}

// The same 8 candidates at a time (4 words, in memory order lo, hi, lo, hi, ...): one 8 x int32
// -> 8 x double conversion, the same scaling, multiply and compare, the lookups again one {x,
// ratio} pair per candidate, the even candidates' pairs in one vector and the odd ones' in
// another, unpacked into x and ratio in candidate order.
MCB_TARGET_AVX512 std::size_t ZigguratCandidatesAvx512(const std::uint64_t* words, std::size_t n,
                                                       double* out, std::uint32_t* rejected) {
  const ZigguratTables& t = Tables();
  const __m512d scale = _mm512_set1_pd(0x1p-23), one = _mm512_set1_pd(1.0);
  const __m256i lane_index = _mm256_set_epi32(7, 6, 5, 4, 3, 2, 1, 0);
  std::size_t count = 0;
  std::size_t k = 0;
  for (; k + 8 <= n; k += 8) {
    const std::uint64_t* w = words + k / 2;
    const __m256i bits = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(w));
    std::size_t i[8];
    for (int b = 0; b < 8; ++b) i[b] = (w[b / 2] >> (32 * (b % 2))) & 0xFF;
    const __m512d u =
        _mm512_sub_pd(_mm512_mul_pd(Int32ToDouble8(_mm256_srli_epi32(bits, 8)), scale), one);
    const __m512d even = RectanglePairs4(t, i[0], i[2], i[4], i[6]);
    const __m512d odd = RectanglePairs4(t, i[1], i[3], i[5], i[7]);
    const __m512d xi = _mm512_unpacklo_pd(even, odd);  // x of 0, 1, ..., 7
    const __m512d ri = _mm512_unpackhi_pd(even, odd);  // ratio of 0, 1, ..., 7
    _mm512_storeu_pd(out + k, _mm512_mul_pd(u, xi));
    const auto outside =
        static_cast<unsigned>(_mm512_cmp_pd_mask(_mm512_abs_pd(u), ri, _CMP_LT_OQ)) ^ 0xFFU;
    // Branch-free: the rejected lanes' indices compressed in order (vpcompressd into a register,
    // then a plain store: the compressing store to memory is slow on some CPUs).
    const __m256i index = _mm256_add_epi32(lane_index, _mm256_set1_epi32(static_cast<int>(k)));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(rejected + count),
                        _mm256_maskz_compress_epi32(static_cast<__mmask8>(outside), index));
    count += kRejectedLanes.count[outside & 0xF] + kRejectedLanes.count[outside >> 4];
  }
  return count + CandidatesScalar(words, k, n, t, out, rejected + count);
}
#else
std::size_t ZigguratCandidatesAvx2(const std::uint64_t* words, std::size_t n, double* out,
                                   std::uint32_t* rejected) {
  return ZigguratCandidatesBaseline(words, n, out, rejected);
}
std::size_t ZigguratCandidatesAvx512(const std::uint64_t* words, std::size_t n, double* out,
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
    const std::size_t count =
        simd::Dispatch(simd::ZigguratCandidatesBaseline, simd::ZigguratCandidatesAvx2,
                       simd::ZigguratCandidatesAvx512, words, m, chunk, rejected);
    for (std::size_t r = 0; r < count; ++r) {
      const std::uint32_t k = rejected[r];
      chunk[k] = FinishRejected(rng, t, static_cast<std::uint32_t>(words[k / 2] >> (32 * (k % 2))));
    }
  }
}

}  // namespace mcb
