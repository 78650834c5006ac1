// Fixed-size row-major matrices for the UKF example (no dependencies): just what the filter
// needs — element access, a tolerant Cholesky factor and a 2x2 inverse.
#ifndef PLANAR_UKF_SMALL_MATRIX_H_
#define PLANAR_UKF_SMALL_MATRIX_H_

#include <array>
#include <cmath>

namespace planar_ukf {

template <int R, int C>
struct Mat {
  std::array<double, static_cast<std::size_t>(R* C)> a{};
  double& operator()(int i, int j) { return a[static_cast<std::size_t>(i * C + j)]; }
  double operator()(int i, int j) const { return a[static_cast<std::size_t>(i * C + j)]; }
};

// Lower-triangular L with A = L L' for a symmetric positive semi-definite A. A zero (or
// round-off negative) pivot gives a zero column, so a singular A (e.g. no motion noise) is
// fine; false when A is clearly not positive semi-definite.
template <int N>
bool Cholesky(const Mat<N, N>& A, Mat<N, N>* L) {
  *L = Mat<N, N>{};
  double scale = 0.0;
  for (int i = 0; i < N; ++i) scale = std::fmax(scale, std::fabs(A(i, i)));
  const double tiny = 1e-14 * (scale > 0.0 ? scale : 1.0);
  for (int j = 0; j < N; ++j) {
    double d = A(j, j);
    for (int k = 0; k < j; ++k) d -= (*L)(j, k) * (*L)(j, k);
    if (d < -1e-9 * (scale > 0.0 ? scale : 1.0)) return false;
    if (d <= tiny) continue;  // zero column
    const double l_jj = std::sqrt(d);
    (*L)(j, j) = l_jj;
    for (int i = j + 1; i < N; ++i) {
      double s = A(i, j);
      for (int k = 0; k < j; ++k) s -= (*L)(i, k) * (*L)(j, k);
      (*L)(i, j) = s / l_jj;
    }
  }
  return true;
}

// Inverse of a 2x2 matrix; false when it is singular.
inline bool Inverse2(const Mat<2, 2>& S, Mat<2, 2>* S_inv) {
  const double det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
  if (!(std::fabs(det) > 0.0) || !std::isfinite(det)) return false;
  (*S_inv)(0, 0) = S(1, 1) / det;
  (*S_inv)(0, 1) = -S(0, 1) / det;
  (*S_inv)(1, 0) = -S(1, 0) / det;
  (*S_inv)(1, 1) = S(0, 0) / det;
  return true;
}

}  // namespace planar_ukf

#endif  // PLANAR_UKF_SMALL_MATRIX_H_
