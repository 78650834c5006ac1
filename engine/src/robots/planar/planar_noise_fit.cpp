// Fitting the planar noise models (see the header). Odometry model: Thrun, Burgard, Fox,
// Probabilistic Robotics (2005), 5.4 and Table 5.6; the alphas are found by least squares on
// squared window errors (a method-of-moments fit), with a non-negativity active set.
// Sensor sigmas: E|e| = sigma sqrt(2/pi) for a zero-mean Gaussian e, fitted linear in range.
#include "mcb/robots/planar/planar_noise_fit.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "mcb/core/angle.h"

namespace mcb {
namespace {

// Least squares y ~ X c with c >= 0 (drop negative coefficients and refit; at most cols times).
Eigen::VectorXd NonNegativeLeastSquares(const Eigen::MatrixXd& X, const Eigen::VectorXd& y) {
  const Eigen::Index p = X.cols();
  std::vector<bool> active(static_cast<std::size_t>(p), true);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(p);
  for (Eigen::Index round = 0; round <= p; ++round) {
    std::vector<Eigen::Index> idx;
    for (Eigen::Index j = 0; j < p; ++j)
      if (active[static_cast<std::size_t>(j)]) idx.push_back(j);
    if (idx.empty()) return c;
    Eigen::MatrixXd A(X.rows(), static_cast<Eigen::Index>(idx.size()));
    for (std::size_t j = 0; j < idx.size(); ++j) A.col(static_cast<Eigen::Index>(j)) = X.col(idx[j]);
    const Eigen::VectorXd sol = A.colPivHouseholderQr().solve(y);
    c.setZero();
    bool negative = false;
    for (std::size_t j = 0; j < idx.size(); ++j) {
      c[idx[j]] = sol[static_cast<Eigen::Index>(j)];
      if (sol[static_cast<Eigen::Index>(j)] < 0.0) {
        active[static_cast<std::size_t>(idx[j])] = false;
        negative = true;
      }
    }
    if (!negative) return c;
  }
  return c.cwiseMax(0.0);
}

// Fits squared errors e2 ~ X c (c >= 0), trimming samples beyond 4 sigma of the fit once.
Eigen::VectorXd FitVariance(const Eigen::MatrixXd& X, const Eigen::VectorXd& e2) {
  Eigen::VectorXd c = NonNegativeLeastSquares(X, e2);
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    const double var = std::max(1e-12, X.row(i).dot(c));
    if (e2[i] <= 25.0 * var) keep.push_back(i);
  }
  if (keep.size() < static_cast<std::size_t>(X.cols()) + 2) return c;
  Eigen::MatrixXd Xk(static_cast<Eigen::Index>(keep.size()), X.cols());
  Eigen::VectorXd yk(static_cast<Eigen::Index>(keep.size()));
  for (std::size_t i = 0; i < keep.size(); ++i) {
    Xk.row(static_cast<Eigen::Index>(i)) = X.row(keep[i]);
    yk[static_cast<Eigen::Index>(i)] = e2[keep[i]];
  }
  return NonNegativeLeastSquares(Xk, yk);
}

// sigma(r) = a + b r from |e| (zero-mean part), rejecting |e - mean| > k sigma, iterated.
// Returns the inlier mask.
std::vector<bool> FitLinearSigma(const std::vector<double>& r, const std::vector<double>& e,
                                 double k, LinearSigma* out, double* mean) {
  const std::size_t n = r.size();
  std::vector<bool> in(n, true);
  *mean = 0.0;
  for (int iter = 0; iter < 8; ++iter) {
    double s = 0.0;
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (in[i]) { s += e[i]; ++m; }
    if (m < 3) break;
    *mean = s / static_cast<double>(m);
    Eigen::MatrixXd X(static_cast<Eigen::Index>(m), 2);
    Eigen::VectorXd y(static_cast<Eigen::Index>(m));
    Eigen::Index row = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!in[i]) continue;
      X(row, 0) = 1.0;
      X(row, 1) = r[i];
      y[row] = std::abs(e[i] - *mean) * std::sqrt(std::numbers::pi / 2.0);
      ++row;
    }
    const Eigen::VectorXd c = NonNegativeLeastSquares(X, y);
    *out = {c[0], c[1]};
    bool changed = false;
    for (std::size_t i = 0; i < n; ++i) {
      const bool now = std::abs(e[i] - *mean) <= k * out->At(r[i]);
      changed |= now != in[i];
      in[i] = now;
    }
    if (!changed) break;
  }
  return in;
}

}  // namespace

double PlanarNoiseModel::DetectionRate(double r_m) const {
  if (!(r_m >= range_min_m && r_m <= range_max_m)) return 0.0;
  if (detection_rate.empty()) return 1.0;
  for (std::size_t i = 0; i < detection_rate.size(); ++i)
    if (r_m < detection_bin_edges_m[i + 1]) return detection_rate[i];
  return detection_rate.back();
}

PlanarNoiseFit FitPlanarNoise(const PlanarRun& run, const BeaconMap& map,
                              const Pose2& camera_in_base, const PlanarNoiseFitOptions& o) {
  PlanarNoiseFit fit;
  PlanarNoiseModel& m = fit.model;
  const std::size_t n = run.steps.size();
  const std::size_t w = static_cast<std::size_t>(std::max(1, o.window_steps));
  // ---- Odometry: windows [k - w, k] of valid steps. ----
  std::vector<double> R(n, 0.0), T(n, 0.0);  // cumulative per-step sum rot^2 and trans^2
  // Unwrapped headings (cumulative wrapped per-step changes): a window may turn by more than pi.
  std::vector<double> h_odom(n, 0.0), h_ref(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) {
    h_odom[k] = h_odom[k - 1] + AngleDiff(run.steps[k].odom.heading_rad, run.steps[k - 1].odom.heading_rad);
    h_ref[k] = h_ref[k - 1] + AngleDiff(run.steps[k].reference.heading_rad,
                                        run.steps[k - 1].reference.heading_rad);
    // The filters' decomposition of the reading (a short step keeps its direction).
    const OdometryIncrement u = DecomposeOdometry(run.steps[k - 1].odom, run.steps[k].odom);
    R[k] = R[k - 1] + u.rot1_rad * u.rot1_rad + u.rot2_rad * u.rot2_rad;
    T[k] = T[k - 1] + u.trans_m * u.trans_m;
  }
  // Windows of w, 2w, 4w and 8w steps: the short ones pin the reference jitter (the regression
  // constant), the long ones carry the odometry's own noise.
  struct Win { double along, len, dth_odom, dth_ref, R, T; };
  std::vector<Win> ws;
  double sum_along = 0.0, sum_len = 0.0, sum_rot_odom = 0.0, sum_rot_ref = 0.0;
  for (std::size_t len = w; len <= 8 * w; len *= 2) {
    std::size_t run_valid = 0;
    for (std::size_t k = 0; k < n; ++k) {
      run_valid = run.steps[k].reference_valid ? run_valid + 1 : 0;
      if (run_valid <= len) continue;
      const PlanarStep& a = run.steps[k - len];
      const PlanarStep& b = run.steps[k];
      const Pose2 ref = Between(a.reference, b.reference);
      const Pose2 odo = Between(a.odom, b.odom);
      Win x;
      x.len = std::hypot(ref.x_m, ref.y_m);
      x.along = x.len > 1e-9 ? (odo.x_m * ref.x_m + odo.y_m * ref.y_m) / x.len : 0.0;
      x.dth_odom = h_odom[k] - h_odom[k - len];
      x.dth_ref = h_ref[k] - h_ref[k - len];
      x.R = R[k] - R[k - len];
      x.T = T[k] - T[k - len];
      ws.push_back(x);
      if (x.len > 0.1) { sum_along += x.along; sum_len += x.len; }
      if (std::abs(x.dth_ref) > 0.1) {
        sum_rot_odom += x.dth_odom * (x.dth_ref > 0 ? 1.0 : -1.0);
        sum_rot_ref += std::abs(x.dth_ref);
      }
    }
  }
  fit.odometry_windows = ws.size();
  if (sum_len > 0.0) m.translation_bias = sum_along / sum_len - 1.0;
  if (sum_rot_ref > 0.0) m.rotation_bias = sum_rot_odom / sum_rot_ref - 1.0;
  if (ws.size() >= 10) {
    const auto N = static_cast<Eigen::Index>(ws.size());
    Eigen::MatrixXd Xh(N, 3), Xt(N, 3);
    Eigen::VectorXd eh2(N), et2(N);
    double sh = 0.0, st = 0.0;
    for (Eigen::Index i = 0; i < N; ++i) {
      const Win& x = ws[static_cast<std::size_t>(i)];
      const double eh = x.dth_odom - (1.0 + m.rotation_bias) * x.dth_ref;
      const double et = x.along - (1.0 + m.translation_bias) * x.len;
      Xh.row(i) << x.R, 2.0 * x.T, 1.0;
      Xt.row(i) << x.T, x.R, 1.0;
      eh2[i] = eh * eh;
      et2[i] = et * et;
      sh += eh * eh;
      st += et * et;
    }
    const Eigen::VectorXd ch = FitVariance(Xh, eh2);
    const Eigen::VectorXd ct = FitVariance(Xt, et2);
    m.alpha1 = ch[0];
    m.alpha2 = ch[1];
    m.alpha3 = ct[0];
    m.alpha4 = ct[1];
    fit.reference_heading_sigma_rad = std::sqrt(ch[2] / 2.0);
    fit.reference_position_sigma_m = std::sqrt(ct[2] / 2.0);
    fit.odometry_heading_rms_rad = std::sqrt(sh / static_cast<double>(N));
    fit.odometry_trans_rms_m = std::sqrt(st / static_cast<double>(N));
  }
  // ---- Sightings. ----
  std::vector<double> r_pred, er, eb, et, r_obs, b_obs;
  for (const auto& s : run.steps) {
    if (!s.reference_valid) continue;
    const Pose2 cam = Compose(s.reference, camera_in_base);
    for (std::uint32_t i = 0; i < s.sighting_count; ++i) {
      const BeaconSighting& z = run.sightings[s.first_sighting + i];
      const Beacon* b = map.Find(z.id);
      if (b == nullptr) continue;
      const Pose2 rel = Between(cam, b->pose);
      const double rp = std::hypot(rel.x_m, rel.y_m);
      r_pred.push_back(rp);
      r_obs.push_back(std::hypot(z.x_m, z.y_m));
      b_obs.push_back(std::atan2(z.y_m, z.x_m));
      er.push_back(r_obs.back() - rp);
      eb.push_back(AngleDiff(b_obs.back(), std::atan2(rel.y_m, rel.x_m)));
      et.push_back(AngleDiff(z.heading_rad, rel.heading_rad));
    }
  }
  fit.sightings_used = r_pred.size();
  if (r_pred.size() < 10) return fit;
  m.bearing_min_rad = *std::min_element(b_obs.begin(), b_obs.end());
  m.bearing_max_rad = *std::max_element(b_obs.begin(), b_obs.end());
  m.range_min_m = *std::min_element(r_obs.begin(), r_obs.end());
  m.range_max_m = *std::max_element(r_obs.begin(), r_obs.end());
  double mean_b = 0.0, mean_t = 0.0;
  const std::vector<bool> in_r = FitLinearSigma(r_pred, er, o.outlier_sigmas, &m.range_sigma, &m.range_bias_m);
  const std::vector<bool> in_b = FitLinearSigma(r_pred, eb, o.outlier_sigmas, &m.bearing_sigma, &mean_b);
  FitLinearSigma(r_pred, et, o.outlier_sigmas, &m.orientation_sigma, &mean_t);
  double max_r = 0.0, max_b = 0.0;
  for (std::size_t i = 0; i < r_pred.size(); ++i) {
    if (in_r[i] && in_b[i]) continue;
    ++fit.outliers;
    max_r = std::max(max_r, std::abs(er[i] - m.range_bias_m));
    max_b = std::max(max_b, std::abs(eb[i] - mean_b));
  }
  m.outlier_rate = static_cast<double>(fit.outliers) / static_cast<double>(r_pred.size());
  if (fit.outliers > 0) {
    m.outlier_range_m = max_r;
    m.outlier_bearing_rad = max_b;
  }
  // Detection rate per range bin over (valid step, beacon) pairs inside the limits.
  const double bin = o.detection_bin_m;
  const auto bins = static_cast<std::size_t>(std::max(1.0, std::ceil((m.range_max_m - m.range_min_m) / bin)));
  m.detection_bin_edges_m.clear();
  for (std::size_t i = 0; i <= bins; ++i)
    m.detection_bin_edges_m.push_back(std::min(m.range_max_m, m.range_min_m + static_cast<double>(i) * bin));
  m.detection_bin_edges_m.back() = m.range_max_m;
  std::vector<double> seen(bins, 0.0), cand(bins, 0.0);
  for (const auto& s : run.steps) {
    if (!s.reference_valid) continue;
    const Pose2 cam = Compose(s.reference, camera_in_base);
    for (const Beacon& b : map.beacons) {
      const Pose2 rel = Between(cam, b.pose);
      const double r = std::hypot(rel.x_m, rel.y_m), bearing = std::atan2(rel.y_m, rel.x_m);
      if (r < m.range_min_m || r > m.range_max_m || bearing < m.bearing_min_rad ||
          bearing > m.bearing_max_rad)
        continue;
      const auto i = std::min(bins - 1, static_cast<std::size_t>((r - m.range_min_m) / bin));
      cand[i] += 1.0;
      ++fit.candidates;
      for (std::uint32_t j = 0; j < s.sighting_count; ++j) {
        if (run.sightings[s.first_sighting + j].id == b.id) {
          seen[i] += 1.0;
          break;
        }
      }
    }
  }
  m.detection_rate.assign(bins, 0.0);
  for (std::size_t i = 0; i < bins; ++i) m.detection_rate[i] = cand[i] > 0.0 ? seen[i] / cand[i] : 0.0;
  return fit;
}

std::string PlanarNoiseFit::Describe() const {
  const PlanarNoiseModel& m = model;
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "odometry (%zu windows): alpha1 %.4g rad2/rad2, alpha2 %.4g rad2/m2, alpha3 %.4g "
                "m2/m2, alpha4 %.4g m2/rad2; translation bias %+.4f, rotation bias %+.4f; "
                "reference jitter %.4f m, %.4f rad\n"
                "camera: bearing [%.3f, %.3f] rad, range [%.3f, %.3f] m; %zu sightings of %zu "
                "candidates; range bias %+.4f m\n"
                "sigma(r) = a + b r: range %.4f + %.4f r m, bearing %.4f + %.4f r rad, "
                "orientation %.4f + %.4f r rad; outliers %.2f%% (range +-%.3f m, bearing +-%.3f rad)\n",
                odometry_windows, m.alpha1, m.alpha2, m.alpha3, m.alpha4, m.translation_bias,
                m.rotation_bias, reference_position_sigma_m, reference_heading_sigma_rad,
                m.bearing_min_rad, m.bearing_max_rad, m.range_min_m, m.range_max_m, sightings_used,
                candidates, m.range_bias_m, m.range_sigma.a, m.range_sigma.b, m.bearing_sigma.a,
                m.bearing_sigma.b, m.orientation_sigma.a, m.orientation_sigma.b,
                100.0 * m.outlier_rate, m.outlier_range_m, m.outlier_bearing_rad);
  std::string out = buf;
  out += "detection rate by range:";
  for (std::size_t i = 0; i < m.detection_rate.size(); ++i) {
    std::snprintf(buf, sizeof buf, " [%.2f,%.2f) %.2f", m.detection_bin_edges_m[i],
                  m.detection_bin_edges_m[i + 1], m.detection_rate[i]);
    out += buf;
  }
  return out + "\n";
}

}  // namespace mcb
