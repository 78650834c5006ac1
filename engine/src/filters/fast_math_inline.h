#pragma once
// Cores of the particle filter's vectorised math, inlined into the kernels' loops (see
// simd_dispatch.h): branch-free IEEE double arithmetic only, so that GCC vectorises a loop that
// calls them and every vector width gives the same bits.
#include <numbers>

#include "filters/simd_dispatch.h"

namespace mcb::fast {

// Rounds to the nearest integer (ties to even) by the 1.5 * 2^52 trick: exact for |x| < 2^51,
// vectorises without SSE4.1's roundpd. T: double or a GCC vector of doubles.
template <class T>
MCB_KERNEL_INLINE T RoundToInt(const T& x) {
  constexpr double kRoundMagic = 6755399441055744.0;  // 1.5 * 2^52
  return (x + kRoundMagic) - kRoundMagic;
}

// sin and cos of x; full accuracy (a few ulp) for |x| up to ~1e6 rad. Cephes (Moshier 1989) sin.c
// minimax polynomials on [-pi/4, pi/4] after a three-part Cody-Waite reduction by pi/2; the
// quadrant then swaps and negates the two (exact selects, no multiplications).
MCB_KERNEL_INLINE void SinCosOne(double x, double* s, double* c) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  // pi/2 in three parts (Cephes DP1..DP3 scaled by 2).
  constexpr double kP1 = 1.5707962512969971, kP2 = 7.5497894158615964e-08,
                   kP3 = 5.3903029534742384e-15;
  constexpr double s1 = 1.58962301576546568060e-10, s2 = -2.50507477628578072866e-8,
                   s3 = 2.75573136213857245213e-6, s4 = -1.98412698295895385996e-4,
                   s5 = 8.33333333332211858878e-3, s6 = -1.66666666666666307295e-1;
  constexpr double c1 = -1.13585365213876817300e-11, c2 = 2.08757008419747316778e-9,
                   c3 = -2.75573141792967388112e-7, c4 = 2.48015872888517045348e-5,
                   c5 = -1.38888888888730564116e-3, c6 = 4.16666666666665929218e-2;
  const double q = RoundToInt(x * kTwoOverPi);
  const double k = q - 4.0 * RoundToInt(q * 0.25);  // quadrant q mod 4 in {-2, -1, 0, 1, 2}
  const double r = ((x - q * kP1) - q * kP2) - q * kP3;
  const double z = r * r;
  const double sr = r + r * z * (((((s1 * z + s2) * z + s3) * z + s4) * z + s5) * z + s6);
  const double cr =
      1.0 - 0.5 * z + z * z * (((((c1 * z + c2) * z + c3) * z + c4) * z + c5) * z + c6);
  // x = r + k pi/2: (sin, cos) = (sr, cr), (cr, -sr), (-sr, -cr), (-cr, sr) for k = 0, 1, +-2, -1.
  const bool odd = k == 1.0 || k == -1.0;
  const double a = odd ? cr : sr;
  const double b = odd ? sr : cr;
  *s = (k < 0.0 || k == 2.0) ? -a : a;
  *c = (k > 0.0 || k == -2.0) ? -b : b;
}

// sin and cos of r for |r| <= pi/4 (no reduction): the two polynomials of SinCosOne.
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

// Wraps an angle into [-pi, pi): a - 2 pi round(a / 2 pi), then pi (and any rounding spill)
// folded back. The vector form of WrapAngle (angle.h), equal to it for |a| < ~1e15.
// T: double or a GCC vector of doubles.
template <class T>
MCB_KERNEL_INLINE T WrapToPi(const T& a) {
  constexpr double kPi = std::numbers::pi;
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  T w = a - kTwoPi * RoundToInt<T>(a * (1.0 / kTwoPi));
  w = w >= kPi ? w - kTwoPi : w;
  return w < -kPi ? w + kTwoPi : w;
}

}  // namespace mcb::fast
