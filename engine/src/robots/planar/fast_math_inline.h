#pragma once
// Cores of the particle filter's vectorised math, inlined into the kernels' loops (see
// simd_dispatch.h): branch-free IEEE double arithmetic only, so that GCC vectorises a loop that
// calls them and every vector width gives the same bits. Reductions use V4d, four explicit lanes.
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>

#include "core/simd_dispatch.h"
#include "core/v4d.h"  // V4d, Load4, Store4 (and the -Wpsabi pragma for V4d's helpers)

namespace mcb::fast {

// Four double lanes as a GCC vector: one ymm register under AVX2, two xmm under SSE2, the same
// element-wise IEEE operations either way. A sum kept per lane (lane l takes elements l mod 4)
// and combined by Total() in a fixed order is therefore the same bits at any vector width.
using v4::V4d;
using v4::Load4;
using v4::Store4;
// p[0..count) (count < 4), the other lanes `fill`: the tail of a column.
MCB_KERNEL_INLINE V4d LoadTail4(const double* p, std::size_t count, double fill) {
  double t[4] = {fill, fill, fill, fill};
  for (std::size_t k = 0; k < count; ++k) t[k] = p[k];
  return Load4(t);
}
MCB_KERNEL_INLINE double Total(const V4d& v) { return (v[0] + v[1]) + (v[2] + v[3]); }
// Lane masks of V4d comparisons (all bits set where true).
using V4m = std::int64_t __attribute__((vector_size(32)));
MCB_KERNEL_INLINE V4d Abs4(const V4d& v) {
  return std::bit_cast<V4d>(std::bit_cast<V4m>(v) & std::numeric_limits<std::int64_t>::max());
}
MCB_KERNEL_INLINE bool Any4(const V4m& m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }

// Rounds to the nearest integer (ties to even) by the 1.5 * 2^52 trick: exact for |x| < 2^51,
// vectorises without SSE4.1's roundpd. T: double or a GCC vector of doubles (fast::V4d).
template <class T>
MCB_KERNEL_INLINE T RoundToInt(const T& x) {
  constexpr double kRoundMagic = 6755399441055744.0;  // 1.5 * 2^52
  return (x + kRoundMagic) - kRoundMagic;
}

// sin and cos of r for |r| <= pi/4 (no reduction): Cephes (Moshier 1989) sin.c minimax
// polynomials.
MCB_KERNEL_INLINE void SinCosSmall(double r, double* s, double* c) {
  constexpr double s1 = 1.58962301576546568060e-10, s2 = -2.50507477628578072866e-8,
                   s3 = 2.75573136213857245213e-6, s4 = -1.98412698295895385996e-4,
                   s5 = 8.33333333332211858878e-3, s6 = -1.66666666666666307295e-1;
  constexpr double c1 = -1.13585365213876817300e-11, c2 = 2.08757008419747316778e-9,
                   c3 = -2.75573141792967388112e-7, c4 = 2.48015872888517045348e-5,
                   c5 = -1.38888888888730564116e-3, c6 = 4.16666666666665929218e-2;
  const double z = r * r;
  *s = r + r * z * (((((s1 * z + s2) * z + s3) * z + s4) * z + s5) * z + s6);
  *c = 1.0 - 0.5 * z + z * z * (((((c1 * z + c2) * z + c3) * z + c4) * z + c5) * z + c6);
}

// sin and cos of x; full accuracy (a few ulp) for |x| up to ~1e6 rad: a three-part Cody-Waite
// reduction by pi/2, SinCosSmall on [-pi/4, pi/4], then the quadrant swaps and negates the two
// (exact selects, no multiplications).
MCB_KERNEL_INLINE void SinCosOne(double x, double* s, double* c) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  // pi/2 in three parts (Cephes DP1..DP3 scaled by 2).
  constexpr double kP1 = 1.5707962512969971, kP2 = 7.5497894158615964e-08,
                   kP3 = 5.3903029534742384e-15;
  const double q = RoundToInt(x * kTwoOverPi);
  const double k = q - 4.0 * RoundToInt(q * 0.25);  // quadrant q mod 4 in {-2, -1, 0, 1, 2}
  const double r = ((x - q * kP1) - q * kP2) - q * kP3;
  double sr, cr;
  SinCosSmall(r, &sr, &cr);
  // x = r + j pi/2 with j = k mod 4 in {0, 1, 2, 3}: (sin, cos) = (sr, cr), (cr, -sr),
  // (-sr, -cr), (-cr, sr). One compare per select (SSE2 vectorises no compound conditions).
  const double j = k < 0.0 ? k + 4.0 : k;
  const bool odd = std::abs(k) == 1.0;
  const double a = odd ? cr : sr;
  const double b = odd ? sr : cr;
  *s = j >= 2.0 ? -a : a;
  *c = std::abs(j - 1.5) < 1.0 ? -b : b;  // j = 1 or 2
}

// Wraps an angle into [-pi, pi): a - 2 pi round(a / 2 pi), then pi (and any rounding spill)
// folded back. The vector form of WrapAngle (angle.h), equal to it for |a| < ~1e15.
// T: double or a GCC vector of doubles (fast::V4d).
template <class T>
MCB_KERNEL_INLINE T WrapToPi(const T& a) {
  constexpr double kPi = std::numbers::pi;
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  T w = a - kTwoPi * RoundToInt<T>(a * (1.0 / kTwoPi));
  w = w >= kPi ? w - kTwoPi : w;
  return w < -kPi ? w + kTwoPi : w;
}

// exp(x) for x <= 0 (weights from log-weights): fdlibm e_exp.c (Sun, 1993), reduction
// x = k ln2 + r with |r| <= ln2 / 2 and its Remez rational approximation, error < 1 ulp. Returns 0
// for x < -707 (below ~1e-307: the 2^k scaling stays a normal number) and for NaN.
MCB_KERNEL_INLINE double ExpNonPositive(double x) {
  constexpr double kLog2e = 1.44269504088896338700e+00;
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
  constexpr double P1 = 1.66666666666666019037e-01, P2 = -2.77777777770155933842e-03,
                   P3 = 6.61375632143793436117e-05, P4 = -1.65339022054652515390e-06,
                   P5 = 4.13813679705723846039e-08;
  const bool in_range = x >= -707.0;
  const double xc = in_range ? x : 0.0;
  const double k = RoundToInt(xc * kLog2e);  // in [-1020, 0]
  const double hi = xc - k * kLn2Hi, lo = k * kLn2Lo;
  const double r = hi - lo;
  const double t = r * r;
  const double c = r - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))));
  const double y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi);
  // 2^k: k + 1023 sits in the low mantissa bits of k + 1023 + 1.5 * 2^52; shift it into the
  // exponent field.
  const double two_k =
      std::bit_cast<double>(std::bit_cast<std::uint64_t>(k + (1023.0 + 6755399441055744.0)) << 52);
  return in_range ? y * two_k : 0.0;
}

// ExpNonPositive four lanes at a time: the same operations lane by lane, so the same bits (for
// fused loops that also sum what they store).
MCB_KERNEL_INLINE V4d ExpNonPositive4(const V4d& x) {
  using V4u = std::uint64_t __attribute__((vector_size(32)));
  constexpr double kLog2e = 1.44269504088896338700e+00;
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
  constexpr double P1 = 1.66666666666666019037e-01, P2 = -2.77777777770155933842e-03,
                   P3 = 6.61375632143793436117e-05, P4 = -1.65339022054652515390e-06,
                   P5 = 4.13813679705723846039e-08;
  const V4d zero{};
  const V4m in_range = x >= -707.0;
  const V4d xc = in_range ? x : zero;
  const V4d k = RoundToInt<V4d>(xc * kLog2e);
  const V4d hi = xc - k * kLn2Hi, lo = k * kLn2Lo;
  const V4d r = hi - lo;
  const V4d t = r * r;
  const V4d c = r - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))));
  const V4d y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi);
  const V4d two_k = std::bit_cast<V4d>(std::bit_cast<V4u>(k + (1023.0 + 6755399441055744.0)) << 52);
  return in_range ? y * two_k : zero;
}

// exp(x) for x <= 0 to a relative 1e-8, for screening (TemperedEssAtLeast, resample.h): the
// reduction of ExpNonPositive4 (the same k, r and 2^k, 0 where it gives 0: x < -707 and NaN),
// then exp(r) by its degree-7 Taylor polynomial instead of the rational approximation: no
// division. For |r| <= ln2 / 2 (+ rounding) the truncation error is below
// |r|^8 / 8! e^|r| / e^-|r| < 1.1e-8 relative, the polynomial's rounding a few ulp.
MCB_KERNEL_INLINE V4d ExpNonPositiveApprox4(const V4d& x) {
  using V4u = std::uint64_t __attribute__((vector_size(32)));
  constexpr double kLog2e = 1.44269504088896338700e+00;
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
  const V4d zero{};
  const V4m in_range = x >= -707.0;
  const V4d xc = in_range ? x : zero;
  const V4d k = RoundToInt<V4d>(xc * kLog2e);
  const V4d r = (xc - k * kLn2Hi) - k * kLn2Lo;
  const V4d p =
      1.0 + r * (1.0 + r * (1.0 / 2 + r * (1.0 / 6 + r * (1.0 / 24 + r * (1.0 / 120 +
                r * (1.0 / 720 + r * (1.0 / 5040)))))));
  const V4d two_k = std::bit_cast<V4d>(std::bit_cast<V4u>(k + (1023.0 + 6755399441055744.0)) << 52);
  return in_range ? p * two_k : zero;
}

}  // namespace mcb::fast
