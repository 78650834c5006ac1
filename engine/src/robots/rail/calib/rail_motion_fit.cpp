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
  const std::vector<double> modelled = ModelledSpeeds(model, log.time_s, log.command_mps);
  double ss_speed = 0.0;
  for (std::size_t k = 0; k + 1 < n; ++k) ss_speed += (r[k] / dt[k]) * (r[k] / dt[k]);
  model.residual_rms_mps = std::sqrt(ss_speed / static_cast<double>(n - 1));
  const int h = std::max(1, static_cast<int>(std::round(options.horizon_s / mean_dt)));
  model.q_m2_per_s = std::max(1e-12, DriftVariance(r, h) / (h * mean_dt));

  model.drift = options.drift;
  if (options.drift == RailDrift::kAbsolute) {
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
  } else {
  // Drift fit (rail_models.h, speed-proportional): r_k = c_k g_k + w_k with c_k = s_k dt_k, g
  // the relative speed error (Gauss-Markov, tau, sigma) and Var[w_k] = (q_s + q_m |s_k|) dt_k,
  // so the drift over a window W of consecutive steps has the second moment
  //   E[(sum_W r)^2] = q_s T_W + q_m L_W + sigma^2 sum_{j,l in W} c_j c_l a^{|j - l|}
  // (T_W its duration, L_W its modelled distance sum |s| dt, a = exp(-mean dt / tau)).
  // Averaged over every window of m steps, m on a grid 1..64, that is linear in (q_s, q_m,
  // sigma^2) given tau: non-negative least squares relative to the measured moments, tau on a
  // log grid 0.05..60 s. (The absolute model's speed error would not grow with speed; on
  // training1 the per-step drift variance per second is 6x larger at 0.2-0.5 m/s than at
  // 0.04 m/s and about 100x smaller standing still, while per metre driven it is about even.)
  std::vector<int> M;
  for (int m = 1; m <= 64 && static_cast<std::size_t>(m) * 4 < n; m = m < 4 ? m + 1 : m * 3 / 2)
    M.push_back(m);
  const std::size_t nr = n - 1;
  std::vector<double> c(nr), l(nr);
  for (std::size_t k = 0; k < nr; ++k) l[k] = std::abs(modelled[k]) * dt[k];
  std::vector<double> cs_r(nr + 1, 0.0), cs_t(nr + 1, 0.0), cs_l(nr + 1, 0.0);
  for (std::size_t k = 0; k < nr; ++k) {
    cs_r[k + 1] = cs_r[k] + r[k];
    cs_t[k + 1] = cs_t[k] + dt[k];
    cs_l[k + 1] = cs_l[k] + l[k];
  }
  // Per window length: the mean squared drift, duration and distance.
  std::vector<double> V(M.size()), T(M.size()), L(M.size());
  for (std::size_t i = 0; i < M.size(); ++i) {
    const auto m = static_cast<std::size_t>(M[i]);
    double d2 = 0.0, t = 0.0, d = 0.0;
    for (std::size_t k = 0; k + m <= nr; ++k) {
      const double D = cs_r[k + m] - cs_r[k];
      d2 += D * D;
      t += cs_t[k + m] - cs_t[k];
      d += cs_l[k + m] - cs_l[k];
    }
    const double windows = static_cast<double>(nr - m + 1);
    V[i] = d2 / windows;
    T[i] = t / windows;
    L[i] = d / windows;
  }
  // Non-negative least squares of three unknowns: the best of the subsets whose own least
  // squares solution is non-negative.
  auto nnls3 = [](const Eigen::MatrixXd& A, const Eigen::VectorXd& b, double* residual) {
    Eigen::Vector3d best = Eigen::Vector3d::Zero();
    *residual = b.squaredNorm();
    for (int mask = 1; mask < 8; ++mask) {
      std::vector<int> cols;
      for (int j = 0; j < 3; ++j)
        if (mask & (1 << j)) cols.push_back(j);
      Eigen::MatrixXd As(A.rows(), static_cast<Eigen::Index>(cols.size()));
      for (std::size_t j = 0; j < cols.size(); ++j)
        As.col(static_cast<Eigen::Index>(j)) = A.col(cols[j]);
      const Eigen::VectorXd x = As.colPivHouseholderQr().solve(b);
      if ((x.array() < 0).any()) continue;
      const double res = (As * x - b).squaredNorm();
      if (res < *residual) {
        *residual = res;
        best.setZero();
        for (std::size_t j = 0; j < cols.size(); ++j) best[cols[j]] = x[static_cast<Eigen::Index>(j)];
      }
    }
    return best;
  };
  double best = std::numeric_limits<double>::infinity();
  const auto rows = static_cast<Eigen::Index>(M.size());
  for (int i = 0; i <= 60; ++i) for (const bool proportional : {options.drift == RailDrift::kProportional}) {
    for (std::size_t k = 0; k < nr; ++k) c[k] = proportional ? modelled[k] * dt[k] : dt[k];
    const double tau = 0.05 * std::pow(1200.0, i / 60.0);
    const double a = std::exp(-mean_dt / tau);
    Eigen::MatrixXd A(rows, 3);
    Eigen::VectorXd b(rows);
    for (std::size_t j = 0; j < M.size(); ++j) {
      const auto m = static_cast<std::size_t>(M[j]);
      // Mean over windows of sum_{p,q} c_p c_q a^|p-q| = sum c^2 + 2 sum_p c_p y_p,
      // y_p = a (y_{p-1} + c_{p-1}).
      double g = 0.0;
      for (std::size_t k = 0; k + m <= nr; ++k) {
        double y = 0.0, sum = 0.0;
        for (std::size_t p = k; p < k + m; ++p) {
          if (p > k) y = a * (y + c[p - 1]);
          sum += c[p] * (c[p] + 2.0 * y);
        }
        g += sum;
      }
      g /= static_cast<double>(nr - m + 1);
      const double wj = V[j] > 0 ? 1.0 / V[j] : 0.0;
      const auto row = static_cast<Eigen::Index>(j);
      A(row, 0) = T[j] * wj;
      A(row, 1) = L[j] * wj;
      A(row, 2) = g * wj;
      b(row) = V[j] * wj;
    }
    double res = 0.0;
    const Eigen::Vector3d x = nnls3(A, b, &res);
    if (res < best) {
      best = res;
      model.gm_tau_s = tau;
      model.q_white_m2_per_s = x[0];
      model.q_white_m2_per_m = x[1];
      model.gm_sigma_rel = proportional ? std::max(std::sqrt(x[2]), 1e-9) : 0.0;
      model.gm_sigma_mps = proportional ? 0.0 : std::sqrt(x[2]);
    }
  }
  }
  // Command-step response error: mean speed residual over 0.5 s after each change of u.
  const int w = std::max(1, static_cast<int>(std::round(0.5 / mean_dt)));
  double num = 0.0, den = 0.0;
  const double rel2 = model.gm_sigma_rel * model.gm_sigma_rel;
  const double gm2 = model.gm_sigma_mps * model.gm_sigma_mps;
  for (std::size_t k = 1; k + static_cast<std::size_t>(w) < n; ++k) {
    const double du = log.command_mps[k] - log.command_mps[k - 1];
    if (du == 0.0) continue;
    double sum_r = 0.0, sum_t = 0.0, sum_d = 0.0;
    for (int j = 0; j < w; ++j) {
      sum_r += r[k + static_cast<std::size_t>(j)];
      sum_t += dt[k + static_cast<std::size_t>(j)];
      sum_d += std::abs(modelled[k + static_cast<std::size_t>(j)]) * dt[k + static_cast<std::size_t>(j)];
    }
    const double m = sum_r / sum_t, mean_speed = sum_d / sum_t;
    num += m * m - gm2 - rel2 * mean_speed * mean_speed;  // beyond the drift model's
    den += du * du;
  }
  model.step_sigma_per_mps = den > 0 && num > 0 ? std::sqrt(num / den) : 0.0;
  return model;
}

}  // namespace mcb
