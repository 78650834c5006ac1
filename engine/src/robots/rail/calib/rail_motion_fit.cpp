// Motion-model fit. The drift of an integrated Gauss-Markov (first-order) speed error with time
// constant tau and stationary sigma over a horizon T is 2 sigma^2 tau^2 (T/tau - 1 + e^{-T/tau})
// (Maybeck, "Stochastic Models, Estimation and Control" vol. 1 (1979), 4.11; Gelb, "Applied
// Optimal Estimation" (1974), Table 3.8-1); white speed noise adds q T.
#include "mcb/robots/rail/calib/rail_motion_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "mcb/robots/rail/calib/smallest_adequate.h"

namespace mcb {

double DriftVariance(const std::vector<double>& r, int n) {
  const std::size_t m = r.size();
  if (n < 1 || static_cast<std::size_t>(n) >= m) return 0.0;
  std::vector<double> cs(m + 1, 0.0);
  for (std::size_t i = 0; i < m; ++i) cs[i + 1] = cs[i] + r[i];
  double mean = 0.0, m2 = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i + static_cast<std::size_t>(n) <= m; ++i) {  // Welford
    const double s = cs[i + static_cast<std::size_t>(n)] - cs[i];
    ++count;
    const double d = s - mean;
    mean += d / static_cast<double>(count);
    m2 += d * (s - mean);
  }
  return count > 1 ? m2 / static_cast<double>(count - 1) : 0.0;
}

Expected<RailMotionModel> FitRailMotion(const RailLog& log, const RailMotionFitOptions& options) {
  if (!log.has_truth())
    return InputError{log.name, "the motion model needs a run with a 'range' column (truth)",
                      "bad_data"};
  const std::size_t n = log.size();
  RailMotionModel model;
  model.kind = options.kind;
  model.horizon_s = options.horizon_s;
  model.wall_stop_m = *std::min_element(log.range_m.begin(), log.range_m.end());
  model.far_stop_m = *std::max_element(log.range_m.begin(), log.range_m.end()) + 0.25;
  std::vector<double> dx(n - 1), dt(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    dx[k] = log.range_m[k + 1] - log.range_m[k];
    dt[k] = log.time_s[k + 1] - log.time_s[k];
  }
  const double mean_dt = (log.time_s.back() - log.time_s.front()) / static_cast<double>(n - 1);
  auto residuals = [&](const RailMotionModel& m, double* sse) {
    const std::vector<double> s = ModelledSpeeds(m, log.time_s, log.command_mps);
    std::vector<double> r(n - 1);
    *sse = 0.0;
    for (std::size_t k = 0; k + 1 < n; ++k) {
      r[k] = dx[k] - s[k] * dt[k];
      *sse += r[k] * r[k];
    }
    return r;
  };
  if (options.kind == RailMotionKind::kFitted) {
    // Gain by least squares at every lag on the grid; the lag with the least squared residual,
    // then the smallest lag that fits as well (smallest_adequate.h): a slow run cannot tell a
    // 0.4 s lag from none, and a lag trusted wrongly runs ahead by lag * speed on a fast run.
    const int lags = static_cast<int>(std::round(options.max_lag_s / 0.01));
    std::vector<RailMotionModel> candidates;
    std::vector<std::vector<double>> losses;
    int best = 0;
    double best_sse = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= lags; ++i) {
      RailMotionModel m = model;
      m.gain = 1.0;
      m.lag_s = 0.01 * i;
      const std::vector<double> s = ModelledSpeeds(m, log.time_s, log.command_mps);
      double num = 0.0, den = 0.0;
      for (std::size_t k = 0; k + 1 < n; ++k) {
        num += dx[k] * s[k] * dt[k];
        den += s[k] * dt[k] * s[k] * dt[k];
      }
      m.gain = den > 0 ? num / den : 1.0;
      double sse = 0.0;
      std::vector<double> r = residuals(m, &sse);
      for (double& v : r) v *= v;
      if (sse < best_sse) {
        best_sse = sse;
        best = i;
      }
      candidates.push_back(m);
      losses.push_back(std::move(r));
    }
    const RailMotionModel& chosen = candidates[static_cast<std::size_t>(SmallestAdequate(losses, best))];
    model.gain = chosen.gain;
    model.lag_s = chosen.lag_s;
    model.best_fit_lag_s = candidates[static_cast<std::size_t>(best)].lag_s;
  }
  double sse = 0.0;
  const std::vector<double> r = residuals(model, &sse);
  double ss_speed = 0.0;
  for (std::size_t k = 0; k + 1 < n; ++k) ss_speed += (r[k] / dt[k]) * (r[k] / dt[k]);
  model.residual_rms_mps = std::sqrt(ss_speed / static_cast<double>(n - 1));
  const int h = std::max(1, static_cast<int>(std::round(options.horizon_s / mean_dt)));
  model.q_m2_per_s = std::max(1e-12, DriftVariance(r, h) / (h * mean_dt));

  // Gauss-Markov fit to the drift curve: V(T) = q_w T + s2 * 2 tau^2 (T/tau - 1 + e^{-T/tau}),
  // relative least squares, (q_w, s2) >= 0 linear given tau, tau on a log grid 0.05..60 s.
  std::vector<double> T, V;
  for (int m = 1; m <= 64 && static_cast<std::size_t>(m) * 4 < n; m = m < 4 ? m + 1 : m * 3 / 2) {
    T.push_back(m * mean_dt);
    V.push_back(DriftVariance(r, m));
  }
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 100; ++i) {
    const double tau = 0.05 * std::pow(1200.0, i / 100.0);
    Eigen::MatrixXd A(static_cast<Eigen::Index>(T.size()), 2);
    Eigen::VectorXd b(static_cast<Eigen::Index>(T.size()));
    for (std::size_t j = 0; j < T.size(); ++j) {
      const double wj = V[j] > 0 ? 1.0 / V[j] : 0.0;
      const auto row = static_cast<Eigen::Index>(j);
      A(row, 0) = T[j] * wj;
      A(row, 1) = 2 * tau * tau * (T[j] / tau - 1 + std::exp(-T[j] / tau)) * wj;
      b(row) = V[j] * wj;
    }
    Eigen::Vector2d c = A.colPivHouseholderQr().solve(b);
    if (c[0] < 0) {  // clamp one coefficient at zero and refit the other
      c[0] = 0;
      c[1] = std::max(0.0, A.col(1).dot(b) / A.col(1).squaredNorm());
    } else if (c[1] < 0) {
      c[1] = 0;
      c[0] = std::max(0.0, A.col(0).dot(b) / A.col(0).squaredNorm());
    }
    const double res = (A * c - b).squaredNorm();
    if (res < best) {
      best = res;
      model.gm_tau_s = tau;
      model.q_white_m2_per_s = c[0];
      model.gm_sigma_mps = std::sqrt(c[1]);
    }
  }
  // Command-step response error: mean speed residual over 0.5 s after each change of u.
  const int w = std::max(1, static_cast<int>(std::round(0.5 / mean_dt)));
  double num = 0.0, den = 0.0;
  const double gm2 = model.gm_sigma_mps * model.gm_sigma_mps;
  for (std::size_t k = 1; k + static_cast<std::size_t>(w) < n; ++k) {
    const double du = log.command_mps[k] - log.command_mps[k - 1];
    if (du == 0.0) continue;
    double sum_r = 0.0, sum_t = 0.0;
    for (int j = 0; j < w; ++j) {
      sum_r += r[k + static_cast<std::size_t>(j)];
      sum_t += dt[k + static_cast<std::size_t>(j)];
    }
    const double m = sum_r / sum_t;
    num += m * m - gm2;
    den += du * du;
  }
  model.step_sigma_per_mps = den > 0 && num > 0 ? std::sqrt(num / den) : 0.0;
  return model;
}

}  // namespace mcb
