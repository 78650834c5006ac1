#pragma once
// The posterior Cramér-Rao lower bound (PCRLB) of a filtering problem, by the recursion of
// Tichavsky, Muravchik and Nehorai, "Posterior Cramér-Rao bounds for discrete-time nonlinear
// filtering", IEEE Trans. Signal Processing 46(5), 1998, Eq. (21):
//   J(k+1) = D22 - D21 (J(k) + D11)^-1 D12,
//   D11 = E[-d2/dx_k dx_k log p(x_{k+1}|x_k)], D12 = E[-d2/dx_k dx_{k+1} log p(x_{k+1}|x_k)] = D21',
//   D22 = E[-d2/dx_{k+1} dx_{k+1} log p(x_{k+1}|x_k)] + E[-d2/dx_{k+1} dx_{k+1} log p(z_{k+1}|x_{k+1})],
// from J(0), the information of the initial belief. Any estimator's error covariance at step k
// is at least J(k)^-1 (in the positive semi-definite order), so sqrt(trace) of a block of
// J(k)^-1 bounds that block's RMSE.
//
// For a motion x_{k+1} = f(x_k) + w_k, Cov w_k = Q_k, with F = J_f_x, the D terms are
// D11 = F' Q^-1 F, D12 = -F' Q^-1, D22 = Q^-1 + (measurement information), and the recursion is
// (matrix inversion lemma) J(k+1) = (Q + F J(k)^-1 F')^-1 + sum_i H_i' R_i^-1 H_i. Pcrlb keeps
// the bound B = J^-1 in that covariance form, which allows a singular Q (a robot at rest, whose
// odometry is exact) or a singular B (a state component known exactly), where the D terms are
// infinite: Predict(F, Q) is B <- F B F' + Q, AddInformation(H, W) is B <- (B^-1 + H' W H)^-1
// written as B - B H' (H B H' + W^-1)^-1 H B. With the expectations taken at one trajectory
// (F, H evaluated at the true states), these are the EKF's covariance equations evaluated at the
// truth; for a linear-Gaussian model the bound is the Kalman filter's covariance exactly.
// StepInformation(D11, D12, D22) is Eq. (21) itself, for models given by their D terms.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <limits>

namespace mcb {

// The bound at one step of a trial, as StepRecord carries it (NaN where there is none).
struct StepBound {
  double position_sigma_m = std::numeric_limits<double>::quiet_NaN();   // sqrt(trace) of the position block
  double heading_sigma_rad = std::numeric_limits<double>::quiet_NaN();  // planar only
};

template <int N>
class Pcrlb {
 public:
  using Matrix = Eigen::Matrix<double, N, N>;

  // The initial belief's covariance (J(0)^-1); may be singular (a component known exactly).
  explicit Pcrlb(const Matrix& initial_covariance) : bound_(initial_covariance) {}

  // Motion x_{k+1} = f(x_k) + w, F = J_f_x at the true x_k, Q = Cov w (PSD, may be singular).
  void Predict(const Matrix& F, const Matrix& Q) {
    bound_ = F * bound_ * F.transpose() + Q;
    Symmetrise();
  }

  // One measurement z = h(x) + v with H = J_h_x at the true x and information W (R^-1 for
  // Gaussian noise, or less: see the robots' bound files for mixtures). Rows with zero
  // information add nothing.
  template <int M>
  void AddInformation(const Eigen::Matrix<double, M, N>& H, const Eigen::Matrix<double, M, 1>& W_diagonal) {
    // Only the rows with information; W^-1 of those.
    for (int i = 0; i < M; ++i) {
      const double w = W_diagonal(i);
      if (!(w > 0.0)) continue;
      const Eigen::Matrix<double, 1, N> h = H.row(i);
      const Eigen::Matrix<double, N, 1> bh = bound_ * h.transpose();
      const double s = h.dot(bh) + 1.0 / w;  // scalar rows: sequential updates are exact
      bound_ -= bh * bh.transpose() / s;
    }
    Symmetrise();
  }

  // Eq. (21) with the information form: J <- D22 - D21 (J + D11)^-1 D12. Needs an invertible J.
  void StepInformation(const Matrix& D11, const Matrix& D12, const Matrix& D22) {
    const Matrix J = Information();
    const Matrix next = D22 - D12.transpose() * (J + D11).ldlt().solve(D12);
    bound_ = next.ldlt().solve(Matrix::Identity());
    Symmetrise();
  }

  // J(k)^-1: the bound on the error covariance.
  const Matrix& bound() const { return bound_; }
  // J(k) (needs an invertible bound).
  Matrix Information() const { return bound_.ldlt().solve(Matrix::Identity()); }

 private:
  void Symmetrise() { bound_ = 0.5 * (bound_ + bound_.transpose()).eval(); }
  Matrix bound_;
};

}  // namespace mcb
