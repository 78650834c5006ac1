// Scalar EKF update (Thrun, Burgard and Fox, "Probabilistic Robotics" (2005), Table 3.3, lines
// 4-6) with chi-square innovation gating (Bar-Shalom, Li and Kirubarajan (2001), 5.4.2 and
// 7.4.3) and the ENMT482 report's BLUE fusion (Eq. 2).
#include "mcb/robots/rail/rail_ekf.h"

#include <algorithm>

namespace mcb {

UpdateResult RailUpdate(RailBelief* b, const RailSensorModel& model, double z, double offset_m,
                        double gate_chi2, double* nis, double var_scale) {
  return RailUpdate(b, model, model.PlausibleSpan(), z, offset_m, gate_chi2, nis, var_scale);
}

UpdateResult BlueAccumulator::Add(const RailBelief& b, const RailSensorModel& model, double z,
                                  double offset_m, double gate_chi2) {
  const int call = calls++;
  const double xe = b.x_m - offset_m;
  if (!std::isfinite(z) || !model.InRange(xe, RangeMargin(b, model))) return UpdateResult::kOutOfRange;
  if (!model.Plausible(z)) {
    ++implausible;
    return UpdateResult::kImplausible;
  }
  const double H = model.JacobianX(xe);
  if (!(std::abs(H) > 1e-9)) return UpdateResult::kOutOfRange;
  const double sigma = model.Sigma(xe);
  const double xi = b.x_m + (z - model.Predict(xe)) / H;  // inverted reading at time t
  const double var = sigma * sigma / (H * H);
  const double d = xi - b.x_m;
  if (!(d * d / (b.P_m2 + var) <= gate_chi2)) {
    ++rejected;
    return UpdateResult::kRejected;
  }
  sum_w += 1.0 / var;
  sum_wx += xi / var;
  ++used;
  accepted_mask |= 1u << call;
  return UpdateResult::kAccepted;
}

bool BlueAccumulator::Apply(RailBelief* b, double gate_chi2, double* nis) const {
  if (used == 0) return false;
  const double z = sum_wx / sum_w, R = 1.0 / sum_w;
  const double S = b->P_m2 + R;
  const double v = z - b->x_m;
  const double d2 = v * v / S;
  if (!(d2 <= gate_chi2)) return false;
  const double K0 = b->P_m2 / S, K1 = b->P01 / S;
  b->x_m += K0 * v;
  b->e_mps += K1 * v;
  const double p00 = b->P_m2, p01 = b->P01;
  b->P_m2 = (1.0 - K0) * p00;
  b->P01 = (1.0 - K0) * p01;
  b->P11 -= K1 * p01;
  *nis = d2;
  return true;
}

}  // namespace mcb
