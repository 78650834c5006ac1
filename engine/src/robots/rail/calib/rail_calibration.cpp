// Rail calibration pipeline (DESIGN.md "Rail robot"; the ENMT482 report, section 1.1 and
// Appendix 1.2-1.3, fits the same quantities with the modified z-score and gradient descent).
#include "mcb/robots/rail/calib/rail_calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "mcb/robots/rail/calib/delay.h"
#include "mcb/robots/rail/calib/error_correlation.h"
#include "mcb/robots/rail/calib/outlier_rules.h"

namespace mcb {
namespace {

std::vector<double> Delayed(const RailLog& log, double delay_s) {
  std::vector<double> x(log.size());
  for (std::size_t k = 0; k < log.size(); ++k)
    x[k] = InterpolateAt(log.time_s, log.range_m, log.time_s[k] - delay_s);
  return x;
}

// Median |z - h(x(t - delay))| over the samples in the usable range of `m` (held-out check).
double HeldOutMisfit(const RailSensorModel& m, const RailLog& log) {
  const std::vector<double> x = Delayed(log, m.delay_s);
  const std::vector<double>& z = log.of(m.sensor);
  std::vector<double> a;
  for (std::size_t k = 0; k < log.size(); ++k)
    if (m.InRange(x[k])) a.push_back(std::abs(z[k] - m.Predict(x[k])));
  return a.empty() ? std::numeric_limits<double>::infinity() : Median(a);
}

void UsableRange(RailSensorModel* m, double lo, double hi, double max_equiv_sigma_m) {
  constexpr double kStep = 0.005;
  const int n = std::max(1, static_cast<int>((hi - lo) / kStep));
  int positive = 0;
  for (int i = 0; i <= n; ++i) positive += m->JacobianX(lo + i * kStep) > 0 ? 1 : 0;
  const double sign = 2 * positive > n + 1 ? 1.0 : -1.0;
  int best_start = 0, best_len = 0, start = 0, len = 0;
  for (int i = 0; i <= n; ++i) {
    const double x = lo + i * kStep;
    const double slope = m->JacobianX(x) * sign;
    const bool good = slope > 0 && m->Sigma(x) / slope <= max_equiv_sigma_m;
    if (good) {
      if (len == 0) start = i;
      if (++len > best_len) {
        best_len = len;
        best_start = start;
      }
    } else {
      len = 0;
    }
  }
  if (best_len == 0) {  // never informative: an empty range (lo > hi) disables the sensor
    m->usable_lo_m = hi;
    m->usable_hi_m = lo;
    return;
  }
  m->usable_lo_m = lo + best_start * kStep;
  m->usable_hi_m = lo + (best_start + best_len - 1) * kStep;
}

}  // namespace

RailSensorModel FitRailSensor(RailSensor sensor, const std::vector<double>& x_m,
                              const std::vector<double>& z, int poly_degree,
                              const RailCalibrationOptions& options) {
  RailSensorModel m;
  m.sensor = sensor;
  m.curve = IsIr(sensor) ? RailCurve::kInverse : RailCurve::kPolynomial;
  const auto spec = RailSensorSpecRange(sensor);
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  for (double v : x_m) {
    x_lo = std::min(x_lo, v);
    x_hi = std::max(x_hi, v);
  }
  const double lo = std::max(spec[0], x_lo), hi = std::min(spec[1], x_hi);
  std::vector<double> xs, zs;
  for (std::size_t i = 0; i < x_m.size(); ++i) {
    if (x_m[i] >= lo && x_m[i] <= hi && std::isfinite(z[i])) {
      xs.push_back(x_m[i]);
      zs.push_back(z[i]);
    }
  }
  m.samples = static_cast<int>(xs.size());
  if (xs.size() < 8) {  // not enough data in range: a disabled sensor
    m.params = m.curve == RailCurve::kInverse ? std::vector<double>{1, 1, 0, 0}
                                              : std::vector<double>{0, 1};
    m.usable_lo_m = 1;
    m.usable_hi_m = 0;
    return m;
  }
  std::vector<double> p0;
  if (m.curve == RailCurve::kPolynomial) {
    p0.assign(static_cast<std::size_t>(poly_degree) + 1, 0.0);
    p0[1] = 1.0;
  }
  const RobustFitResult fit = RobustFitCurve(m.curve, xs, zs, p0, options.fit);
  m.params = fit.params;
  m.sigma0 = fit.sigma0;
  m.sigma1 = fit.sigma1;
  m.sigma_min = std::max(1e-4, 0.25 * fit.inlier_rms);
  m.fit_rms = fit.inlier_rms;
  m.inliers = fit.inliers;
  m.outlier_rate = 1.0 - static_cast<double>(fit.inliers) / static_cast<double>(xs.size());
  std::vector<double> outliers;
  for (std::size_t i = 0; i < xs.size(); ++i)
    if (!fit.inlier[i]) outliers.push_back(zs[i]);
  std::sort(outliers.begin(), outliers.end());
  if (!outliers.empty()) {
    for (int q = 0; q <= 20; ++q)
      m.outlier_quantiles.push_back(outliers[static_cast<std::size_t>(
          std::round(q / 20.0 * static_cast<double>(outliers.size() - 1)))]);
  }
  UsableRange(&m, lo, hi, options.max_equiv_sigma_m);
  return m;
}

Expected<RailModels> CalibrateRail(const RailLog& calibration, const RailLog& motion,
                                   const RailCalibrationOptions& options) {
  for (const RailLog* log : {&calibration, &motion}) {
    if (!log->has_truth())
      return InputError{log->name, "calibration needs a run with a 'range' column (truth)",
                        "bad_data"};
  }
  RailModels models;
  models.calibration_file = calibration.name;
  models.motion_file = motion.name;
  models.options = std::string(options.fit.rule == OutlierRule::kIrls ? "irls" : "modified_z") +
                   "|" + (options.fit.method == FitMethod::kLevenbergMarquardt ? "lm" : "gd");
  for (int i = 0; i < kRailSensorCount; ++i) {
    const auto sensor = static_cast<RailSensor>(i);
    const std::vector<int> degrees = sensor == RailSensor::kSonar1 ? std::vector<int>{1, 3}
                                                                   : std::vector<int>{1};
    RailSensorModel best;
    double best_misfit = std::numeric_limits<double>::infinity();
    for (int degree : degrees) {
      RailSensorModel m = FitRailSensor(sensor, calibration.range_m, calibration.of(sensor),
                                        degree, options);
      if (options.detect_delays && m.usable_lo_m < m.usable_hi_m) {
        const DelayEstimate d = EstimateDelay(m, motion.time_s, motion.range_m, motion.of(sensor),
                                              options.max_delay_s);
        if (d.delay_s > 0) {
          m = FitRailSensor(sensor, Delayed(calibration, d.delay_s), calibration.of(sensor),
                            degree, options);
        }
        m.delay_s = d.delay_s;
        m.best_fit_delay_s = d.best_fit_delay_s;
      }
      // A higher degree must predict the other run at least 5% better to be kept.
      const double misfit = HeldOutMisfit(m, motion);
      if (best_misfit == std::numeric_limits<double>::infinity() || misfit < 0.95 * best_misfit) {
        best = m;
        best_misfit = misfit;
      }
    }
    if (best.usable_lo_m < best.usable_hi_m) {
      const ErrorCorrelation c =
          FitErrorCorrelation(best, Delayed(calibration, best.delay_s), calibration.of(sensor));
      best.corr_fraction = c.fraction;
      best.corr_length_m = c.length_m;
    }
    models.sensors[i] = best;
  }
  auto motion_model = FitRailMotion(motion, options.motion);
  if (!motion_model) return motion_model.error();
  models.motion = *motion_model;
  return models;
}

std::string RailCalibrationReport(const RailModels& models) {
  std::string out;
  char buf[512];
  std::snprintf(buf, sizeof buf, "Rail sensor models (fitted on %s, delays from %s, %s)\n",
                models.calibration_file.c_str(), models.motion_file.c_str(),
                models.options.c_str());
  out += buf;
  out += "sensor  h(x)                                        sigma(x)            usable m     "
         "outliers  delay s  rms\n";
  for (const RailSensorModel& m : models.sensors) {
    std::string h;
    if (m.curve == RailCurve::kInverse) {
      std::snprintf(buf, sizeof buf, "%.4g/(%.4g+x)%+.4g%+.4gx", m.params[0], m.params[1],
                    m.params[2], m.params[3]);
      h = buf;
    } else {
      for (std::size_t j = 0; j < m.params.size(); ++j) {
        std::snprintf(buf, sizeof buf, j == 0 ? "%.4g" : j == 1 ? "%+.4gx" : "%+.4gx^%zu",
                      m.params[j], j);
        h += buf;
      }
    }
    std::snprintf(buf, sizeof buf, "%-7s %-43s %-8.3g%+-8.3gx   %.3f-%.3f  %5.1f%%    %.2f     %.3g\n",
                  std::string(RailSensorName(m.sensor)).c_str(), h.c_str(), m.sigma0, m.sigma1,
                  m.usable_lo_m, m.usable_hi_m, 100.0 * m.outlier_rate, m.delay_s, m.fit_rms);
    out += buf;
  }
  for (const RailSensorModel& m : models.sensors) {
    if (!(m.best_fit_delay_s > m.delay_s)) continue;  // (a loaded models file has no best fit)
    std::snprintf(buf, sizeof buf,
                  "  %s: least misfit at delay %.2f s; %.2f s fits as well (smaller delay kept)\n",
                  std::string(RailSensorName(m.sensor)).c_str(), m.best_fit_delay_s, m.delay_s);
    out += buf;
  }
  for (const RailSensorModel& m : models.sensors) {
    if (!(m.corr_fraction > 0.0 && m.corr_length_m > 0.0)) continue;
    std::snprintf(buf, sizeof buf,
                  "  %s: error correlation %.3g exp(-|dx| / %.3g m) over position (the EKF's "
                  "sensor error state and rail-sim's shared error)\n",
                  std::string(RailSensorName(m.sensor)).c_str(), m.corr_fraction, m.corr_length_m);
    out += buf;
  }
  const RailMotionModel& mm = models.motion;
  const char* kind = mm.kind == RailMotionKind::kFitted ? "fitted"
                     : mm.kind == RailMotionKind::kReport ? "report" : "command";
  std::snprintf(buf, sizeof buf,
                "Motion model (%s, from %s): speed = %.4f * u(t - %.2f s); speed error rms %.4f "
                "m/s\n  position-state process noise q = %.3g m^2/s (drift at %.2f s); drift "
                "(filter state and simulation) %s: %s speed error Gauss-Markov tau %.3g s, "
                "sigma %.3g%s, white %.3g m^2/s + %.3g m^2/m driven; wall stop %.4f m; command-step "
                "speed error %.3g x |du|\n",
                kind, models.motion_file.c_str(), mm.gain, mm.lag_s, mm.residual_rms_mps,
                mm.q_m2_per_s, mm.horizon_s, RailDriftName(mm.drift),
                mm.gm_sigma_rel > 0 ? "relative" : "absolute",
                mm.gm_tau_s, DriftSigma(mm), mm.gm_sigma_rel > 0 ? "" : " m/s", mm.q_white_m2_per_s,
                mm.q_white_m2_per_m, mm.wall_stop_m, mm.step_sigma_per_mps);
  out += buf;
  if (mm.kind == RailMotionKind::kFitted && mm.best_fit_lag_s > mm.lag_s) {
    std::snprintf(buf, sizeof buf,
                  "  least squares at lag %.2f s; %.2f s fits as well (smaller lag kept)\n",
                  mm.best_fit_lag_s, mm.lag_s);
    out += buf;
  }
  return out;
}

}  // namespace mcb
