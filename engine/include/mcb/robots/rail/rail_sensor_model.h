#pragma once
// A fitted rail range sensor, Z = h(x) + V(x) (DESIGN.md): the mean reading h at position x
// (m from the wall), its Jacobian, the noise standard deviation sigma(x), the usable range, the
// outlier rate and the reading delay. Pure value type: no RNG, no I/O.
//
//   kPolynomial: h(x) = c0 + c1 x + c2 x^2 + ...            (sonars; readings in m)
//   kInverse:    h(x) = k1 / (k2 + x) + k3 + k4 x            (Sharp IR; readings in V)
//   sigma(x) = max(sigma_min, s0 + s1 x)                     (in reading units)
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "mcb/robots/rail/rail_log.h"

namespace mcb {

enum class RailCurve { kPolynomial, kInverse };

// h and dh/dx of a curve with parameters p (see above). Preconditions: kInverse has 4 params
// and k2 + x > 0.
// Inline: the EKF evaluates them per reading.
inline double EvalRailCurve(RailCurve curve, const std::vector<double>& p, double x_m) {
  if (curve == RailCurve::kInverse) return p[0] / (p[1] + x_m) + p[2] + p[3] * x_m;
  double h = 0.0;  // Horner
  for (std::size_t i = p.size(); i-- > 0;) h = h * x_m + p[i];
  return h;
}
inline double EvalRailCurveSlope(RailCurve curve, const std::vector<double>& p, double x_m) {
  if (curve == RailCurve::kInverse) {
    const double d = p[1] + x_m;
    return -p[0] / (d * d) + p[3];
  }
  double s = 0.0;
  for (std::size_t i = p.size(); i-- > 1;) s = s * x_m + static_cast<double>(i) * p[i];
  return s;
}
// Column forms for the simulator and the bound: out[k] = EvalRailCurve(curve, p, x[k]) (the
// slope), the same arithmetic per element, in loops the compiler vectorises.
void EvalRailCurveColumn(RailCurve curve, const std::vector<double>& p, const double* x_m,
                         double* out, std::size_t n);
void EvalRailCurveSlopeColumn(RailCurve curve, const std::vector<double>& p, const double* x_m,
                              double* out, std::size_t n);
// d h / d p_i, written to J_h_p (size p.size()).
void EvalRailCurveParamJacobian(RailCurve curve, const std::vector<double>& p, double x_m,
                                double* J_h_p);

// The readings a sensor can give: [lo, hi] (RailSensorModel::PlausibleSpan).
struct RailReadingSpan {
  double lo = 0.0, hi = 0.0;
  bool Contains(double z) const { return z >= lo && z <= hi; }
};

struct RailSensorModel {
  RailSensor sensor = RailSensor::kSonar1;
  RailCurve curve = RailCurve::kPolynomial;
  std::vector<double> params;            // see the curve formulas above
  double sigma0 = 0.01, sigma1 = 0.0;    // sigma(x) = s0 + s1 x, reading units
  double sigma_min = 1e-3;
  double usable_lo_m = 0.0, usable_hi_m = 5.0;
  double outlier_rate = 0.0;             // fraction of readings in range that are outliers
  // Quantiles 0, 0.05, .., 1 of the outlier readings seen (simulation draws from them).
  std::vector<double> outlier_quantiles;
  double delay_s = 0.0;                  // reading at t reflects the position at t - delay_s
  double best_fit_delay_s = 0.0;         // least-misfit delay (robots/rail/calib/delay.h; report only)
  double fit_rms = 0.0;                  // inlier residual RMS, reading units (report)
  int inliers = 0, samples = 0;          // fit statistics (report)
  // Correlation of the standardised error of two readings |dx| apart: corr_fraction
  // exp(-|dx| / corr_length_m) (robots/rail/calib/error_correlation.h; 0: none fitted).
  double corr_fraction = 0.0, corr_length_m = 0.0;

  double Predict(double x_m) const { return EvalRailCurve(curve, params, x_m); }
  // J_z_x = dh/dx at x.
  double JacobianX(double x_m) const { return EvalRailCurveSlope(curve, params, x_m); }
  // An outlier reading for a uniform draw u in [0, 1) (inverse CDF, linear between quantiles).
  double OutlierAt(double u) const;
  double Sigma(double x_m) const { return std::max(sigma_min, sigma0 + sigma1 * x_m); }
  // out[k] = Predict(x[k]), JacobianX(x[k]), Sigma(x[k]) (bit for bit).
  void PredictColumn(const double* x_m, double* out, std::size_t n) const {
    EvalRailCurveColumn(curve, params, x_m, out, n);
  }
  void JacobianXColumn(const double* x_m, double* out, std::size_t n) const {
    EvalRailCurveSlopeColumn(curve, params, x_m, out, n);
  }
  void SigmaColumn(const double* x_m, double* out, std::size_t n) const {
    for (std::size_t k = 0; k < n; ++k) out[k] = std::max(sigma_min, sigma0 + sigma1 * x_m[k]);
  }
  bool InRange(double x_m, double margin_m = 0.0) const {
    return x_m >= usable_lo_m - margin_m && x_m <= usable_hi_m + margin_m;
  }
  // A reading is plausible when it lies within 4 sigma of h over the usable range; others
  // (sonar1's 0.01 m and 8 m no-echo values, a saturated IR) carry no position information.
  bool Plausible(double z) const { return PlausibleSpan().Contains(z); }
  RailReadingSpan PlausibleSpan() const {
    const double a = Predict(usable_lo_m), b = Predict(usable_hi_m);
    const double pad = 4.0 * std::max(Sigma(usable_lo_m), Sigma(usable_hi_m));
    return {std::min(a, b) - pad, std::max(a, b) + pad};
  }
};

}  // namespace mcb
