// Rail world bound (the model: rail_crlb.h). Recursion: Tichavsky, Muravchik and Nehorai (1998),
// Eq. (21), in the covariance form of stats/pcrlb.h; Gauss-Markov discretisation: Gelb, "Applied
// Optimal Estimation" (1974), 3.8.
#include "mcb/robots/rail/rail_crlb.h"

#include <algorithm>
#include <cmath>

#include "mcb/robots/rail/calib/delay.h"

namespace mcb {

std::vector<StepBound> RailSimulatorBound(const std::vector<double>& time_s,
                                          const std::vector<double>& truth_m, const RailModels& models,
                                          double initial_sigma_m) {
  const RailMotionModel& m = models.motion;
  const std::size_t n = std::min(time_s.size(), truth_m.size());
  std::vector<StepBound> out(n);
  Pcrlb<2> bound(Eigen::Vector2d(initial_sigma_m * initial_sigma_m, m.gm_sigma_mps * m.gm_sigma_mps).asDiagonal());
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) {
      const double dt = time_s[k] - time_s[k - 1];
      const double a = std::exp(-dt / std::max(m.gm_tau_s, 1e-6));
      Eigen::Matrix2d F;
      F << 1.0, dt, 0.0, a;
      const Eigen::Matrix2d Q =
          Eigen::Vector2d(m.q_white_m2_per_s * dt, m.gm_sigma_mps * m.gm_sigma_mps * (1.0 - a * a)).asDiagonal();
      bound.Predict(F, Q);
    }
    for (const RailSensorModel& s : models.sensors) {
      const double xd = s.delay_s > 0 ? InterpolateAt(time_s, truth_m, time_s[k] - s.delay_s) : truth_m[k];
      const double slope = s.JacobianX(xd), sigma = s.Sigma(xd);
      if (!std::isfinite(slope) || !(sigma > 0.0)) continue;
      const Eigen::Matrix<double, 1, 2> H(slope, -s.delay_s * slope);
      bound.AddInformation<1>(H, Eigen::Matrix<double, 1, 1>((1.0 - s.outlier_rate) / (sigma * sigma)));
    }
    out[k].position_sigma_m = std::sqrt(std::max(0.0, bound.bound()(0, 0)));
  }
  return out;
}

}  // namespace mcb
