// Rail sensor curves. The inverse form generalises the report's IR model
// h = k1 / (k2 + x) + k3 x (ENMT482 report, Appendix 1.1) with a constant offset.
#include "mcb/robots/rail/rail_sensor_model.h"

#include <algorithm>
#include <cstddef>

namespace mcb {

void EvalRailCurveColumn(RailCurve curve, const std::vector<double>& p, const double* x_m,
                         double* out, std::size_t n) {
  if (curve == RailCurve::kInverse) {
    const double p0 = p[0], p1 = p[1], p2 = p[2], p3 = p[3];
    for (std::size_t k = 0; k < n; ++k) out[k] = p0 / (p1 + x_m[k]) + p2 + p3 * x_m[k];
    return;
  }
  for (std::size_t k = 0; k < n; ++k) out[k] = 0.0;
  for (std::size_t i = p.size(); i-- > 0;) {  // Horner, one coefficient per pass
    const double c = p[i];
    for (std::size_t k = 0; k < n; ++k) out[k] = out[k] * x_m[k] + c;
  }
}

void EvalRailCurveSlopeColumn(RailCurve curve, const std::vector<double>& p, const double* x_m,
                              double* out, std::size_t n) {
  if (curve == RailCurve::kInverse) {
    const double p0 = p[0], p1 = p[1], p3 = p[3];
    for (std::size_t k = 0; k < n; ++k) {
      const double d = p1 + x_m[k];
      out[k] = -p0 / (d * d) + p3;
    }
    return;
  }
  for (std::size_t k = 0; k < n; ++k) out[k] = 0.0;
  for (std::size_t i = p.size(); i-- > 1;) {
    const double c = static_cast<double>(i) * p[i];
    for (std::size_t k = 0; k < n; ++k) out[k] = out[k] * x_m[k] + c;
  }
}

void EvalRailCurveParamJacobian(RailCurve curve, const std::vector<double>& p, double x_m,
                                double* J_h_p) {
  if (curve == RailCurve::kInverse) {
    const double d = p[1] + x_m;
    J_h_p[0] = 1.0 / d;
    J_h_p[1] = -p[0] / (d * d);
    J_h_p[2] = 1.0;
    J_h_p[3] = x_m;
    return;
  }
  double xp = 1.0;
  for (std::size_t i = 0; i < p.size(); ++i, xp *= x_m) J_h_p[i] = xp;
}

double RailSensorModel::OutlierAt(double u) const {
  if (outlier_quantiles.empty()) return Predict(0.5 * (usable_lo_m + usable_hi_m));
  if (outlier_quantiles.size() == 1) return outlier_quantiles[0];
  const double pos = u * static_cast<double>(outlier_quantiles.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(pos), outlier_quantiles.size() - 2);
  const double a = pos - static_cast<double>(i);
  return outlier_quantiles[i] + a * (outlier_quantiles[i + 1] - outlier_quantiles[i]);
}

}  // namespace mcb
