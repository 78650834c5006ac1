// MRCLAM noise calibration (the estimators: mrclam_noise_fit.h). Robust scale: the median
// absolute deviation times 1.4826, the normal's consistency factor (Huber & Ronchetti, Robust
// Statistics, 2009, Sec. 5.1).
#include "mcb/robots/planar/mrclam_noise_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>

#include "mcb/core/angle.h"
#include "mcb/robots/planar/mrclam_run.h"
#include "mcb/stats/robust.h"

namespace mcb {
namespace {

// Median of v (empty -> 0: a run with no sighting has no offset).
double MedianOrZero(std::vector<double> v) { return v.empty() ? 0.0 : Median(std::move(v)); }

double RobustSigma(const std::vector<double>& v, double center) {
  std::vector<double> dev(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) dev[i] = std::abs(v[i] - center);
  return 1.4826 * MedianOrZero(std::move(dev));
}

double Quantile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(p * static_cast<double>(v.size()),
                                                     static_cast<double>(v.size() - 1)))];
}

// Indices of the residuals within 5 robust sigmas of their median (drops slips and Vicon
// glitches).
std::vector<std::size_t> Inliers(const std::vector<double>& e) {
  const double med = MedianOrZero(e), limit = 5.0 * RobustSigma(e, med);
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < e.size(); ++i)
    if (std::abs(e[i] - med) <= limit) keep.push_back(i);
  return keep;
}

// y ~ a x1 + b x2 by least squares, refitted on the inliers of the first fit.
Eigen::Vector2d RobustFit2(const std::vector<double>& y, const std::vector<double>& x1,
                           const std::vector<double>& x2) {
  auto fit = [&](const std::vector<std::size_t>& rows) {
    Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    for (std::size_t i : rows) {
      const Eigen::Vector2d x(x1[i], x2[i]);
      A += x * x.transpose();
      b += x * y[i];
    }
    return Eigen::Vector2d(A.ldlt().solve(b));
  };
  std::vector<std::size_t> all(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) all[i] = i;
  const Eigen::Vector2d c = fit(all);
  std::vector<double> e(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) e[i] = y[i] - c[0] * x1[i] - c[1] * x2[i];
  const std::vector<std::size_t> keep = Inliers(e);
  return keep.size() >= 20 ? fit(keep) : c;
}

// The inlying residuals' mean square per second of window.
double VariancePerSecond(const std::vector<double>& e, double window_s) {
  double ss = 0.0;
  const std::vector<std::size_t> keep = Inliers(e);
  for (std::size_t i : keep) ss += e[i] * e[i];
  return keep.empty() ? 0.0 : ss / static_cast<double>(keep.size()) / window_s;
}

// A sighting's place in the fit: which run, which landmark, when.
struct SightingKey {
  std::size_t run;
  int id;
  double time_s;
};

// One odometry window: the truth's forward displacement and turn over the steps [first, last)
// of a run (whose velocities the model integrates step by step, as the filters do).
struct Window {
  double fwd_truth, turn_truth;
  const PlanarStep* first;
  const PlanarStep* last;
  std::size_t run;  // which run, for the residuals' serial correlation
};

// Sums over a window's steps: the measured displacement and turn (v dt, w dt), the measured
// |turn| signed by the direction of travel, and the model's displacement.
struct WindowSums {
  double fwd = 0.0, turn = 0.0, signed_abs_turn = 0.0, abs_turn = 0.0, model_fwd = 0.0;
};
WindowSums Sum(const Window& w, const VelocityOdometryNoise& q) {
  WindowSums out;
  for (const PlanarStep* s = w.first; s != w.last; ++s) {
    const double dt = (s + 1)->time_s - s->time_s, v = s->odom_v_mps, wr = s->odom_w_radps;
    out.fwd += v * dt;
    out.turn += wr * dt;
    out.signed_abs_turn += (v > 0.0 ? 1.0 : v < 0.0 ? -1.0 : 0.0) * std::abs(wr * dt);
    out.abs_turn += std::abs(wr * dt);
    out.model_fwd += q.Displacement(v, wr, dt);
  }
  return out;
}

void FitCorrelation(const std::vector<SightingKey>& keys, const std::vector<double>& e,
                    double sigma, double* fraction, double* time_s);

// The serial correlation of the odometry model's residuals between the (consecutive) windows of
// a run, as for sightings (FitCorrelation; one "landmark" per run, a window's time its start):
// the slowly varying part of the odometry error (drift and scale that change along a run).
void FitSlowOdometryError(const std::vector<Window>& w, const std::vector<double>& e_fwd,
                          const std::vector<double>& e_turn, OdometryCorrelation* slow) {
  std::vector<SightingKey> keys(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) keys[i] = {w[i].run, 0, w[i].first->time_s};
  FitCorrelation(keys, e_fwd, RobustSigma(e_fwd, MedianOrZero(e_fwd)), &slow->forward_fraction,
                 &slow->forward_time_s);
  FitCorrelation(keys, e_turn, RobustSigma(e_turn, MedianOrZero(e_turn)), &slow->turn_fraction,
                 &slow->turn_time_s);
}

// The velocity-odometry model (planar_motion_model.h, VelocityOdometryNoise) by least squares on
// the windows: forward = v_scale sum(v dt) + forward_per_rad w_scale sum(|w| dt) (w_scale from a
// first turn fit through the origin), then turn = w_scale sum(w dt) + turn_per_m sum(model
// displacement); noise per unit time from the residuals.
// The turn noise per second and per radian turned (MrclamNoiseFit::odometry_turn_split): the
// inlying squared residuals e^2 ~ a window_s + b |turn| by least squares, each coefficient >= 0
// (one at 0: the other alone).
void FitTurnNoiseSplit(const std::vector<double>& e_turn, const std::vector<double>& abs_turn,
                       double window_s, VelocityOdometryNoise* q) {
  const std::vector<std::size_t> keep = Inliers(e_turn);
  Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  for (std::size_t i : keep) {
    const Eigen::Vector2d x(window_s, abs_turn[i]);
    A += x * x.transpose();
    b += x * (e_turn[i] * e_turn[i]);
  }
  Eigen::Vector2d c = A.ldlt().solve(b);
  if (!(c[1] > 0.0)) c = Eigen::Vector2d(A(0, 0) > 0.0 ? b[0] / A(0, 0) : 0.0, 0.0);
  if (!(c[0] > 0.0)) c = Eigen::Vector2d(0.0, A(1, 1) > 0.0 ? b[1] / A(1, 1) : 0.0);
  q->q_w_rad2ps = std::max(0.0, c[0]);
  q->q_w_per_rad = std::max(0.0, c[1]);
}

void FitOdometry(const std::vector<Window>& w, double window_s, VelocityOdometryNoise* q,
                 VelocityOdometryNoise* split, OdometryCorrelation* slow) {
  const std::size_t n = w.size();
  std::vector<double> fwd(n), turn(n), fwd_odo(n), turn_odo(n), lost(n), made_good(n);
  std::vector<WindowSums> sums(n);
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sums[i] = Sum(w[i], *q);
    fwd[i] = w[i].fwd_truth;
    turn[i] = w[i].turn_truth;
    fwd_odo[i] = sums[i].fwd;
    turn_odo[i] = sums[i].turn;
    sxy += turn[i] * turn_odo[i];
    sxx += turn_odo[i] * turn_odo[i];
  }
  const double w_scale0 = sxx > 0.0 ? sxy / sxx : 1.0;
  for (std::size_t i = 0; i < n; ++i) lost[i] = w_scale0 * sums[i].signed_abs_turn;
  const Eigen::Vector2d f = RobustFit2(fwd, fwd_odo, lost);
  q->v_scale = f[0];
  q->forward_per_rad = std::min(0.0, f[1]);
  q->w_scale = w_scale0;
  for (std::size_t i = 0; i < n; ++i) made_good[i] = Sum(w[i], *q).model_fwd;
  const Eigen::Vector2d t = RobustFit2(turn, turn_odo, made_good);
  q->w_scale = t[0];
  q->turn_per_m = t[1];
  std::vector<double> e_fwd(n), e_turn(n), abs_turn(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = Sum(w[i], *q).model_fwd;
    e_fwd[i] = fwd[i] - d;
    e_turn[i] = turn[i] - (q->w_scale * turn_odo[i] + q->turn_per_m * d);
    abs_turn[i] = std::abs(q->w_scale) * sums[i].abs_turn;
  }
  q->q_v_m2ps = VariancePerSecond(e_fwd, window_s);
  q->q_w_rad2ps = VariancePerSecond(e_turn, window_s);
  *split = *q;
  FitTurnNoiseSplit(e_turn, abs_turn, window_s, split);
  FitSlowOdometryError(w, e_fwd, e_turn, slow);
}


// The serial correlation of residuals e (centred; sigma their robust scale) between sightings of
// the same landmark on the same run (sighting_correlation.h): the pooled products of the inlying
// pairs (|e| <= 3 sigma) in lag bins up to 64 s over the inliers' mean square, fitted by least
// squares (bins weighed equally) as fraction exp(-lag / time_s), time_s on a grid of 0.25 to
// 64 s (5% steps), fraction in [0, 1].
void FitCorrelation(const std::vector<SightingKey>& keys, const std::vector<double>& e,
                    double sigma, double* fraction, double* time_s) {
  constexpr std::array<double, 9> kEdges{0.0, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0};
  constexpr std::size_t kBins = kEdges.size() - 1;
  // Each run about its own median: a robot's constant bias is not a landmark's correlation.
  std::size_t runs = 0;
  for (const SightingKey& k : keys) runs = std::max(runs, k.run + 1);
  std::vector<std::vector<double>> of_run(runs);
  for (std::size_t i = 0; i < e.size(); ++i)
    if (std::abs(e[i]) <= 3.0 * sigma) of_run[keys[i].run].push_back(e[i]);
  std::vector<double> centre(runs);
  for (std::size_t r = 0; r < runs; ++r) centre[r] = MedianOrZero(of_run[r]);
  std::vector<double> x(e.size());
  std::vector<std::size_t> order;
  double ss = 0.0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (!(std::abs(e[i]) <= 3.0 * sigma)) continue;
    x[i] = e[i] - centre[keys[i].run];
    order.push_back(i);
    ss += x[i] * x[i];
  }
  if (order.size() < 20 || ss <= 0.0) return;
  const double var = ss / static_cast<double>(order.size());
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (keys[a].run != keys[b].run) return keys[a].run < keys[b].run;
    if (keys[a].id != keys[b].id) return keys[a].id < keys[b].id;
    return keys[a].time_s < keys[b].time_s;
  });
  std::array<double, kBins> prod{}, lag{}, pairs{};
  for (std::size_t a = 0; a < order.size(); ++a) {
    const SightingKey& ka = keys[order[a]];
    for (std::size_t b = a + 1; b < order.size(); ++b) {
      const SightingKey& kb = keys[order[b]];
      const double d = kb.time_s - ka.time_s;
      if (kb.run != ka.run || kb.id != ka.id || d > kEdges.back()) break;
      if (!(d > 0.0)) continue;  // the same step: no lag to learn from
      std::size_t bin = 0;
      while (d > kEdges[bin + 1]) ++bin;
      prod[bin] += x[order[a]] * x[order[b]];
      lag[bin] += d;
      pairs[bin] += 1.0;
    }
  }
  std::vector<double> rho, at;
  for (std::size_t bin = 0; bin < kBins; ++bin) {
    if (pairs[bin] < 20.0) continue;
    rho.push_back(prod[bin] / pairs[bin] / var);
    at.push_back(lag[bin] / pairs[bin]);
  }
  if (rho.size() < 3) return;
  double best = INFINITY;
  for (double tau = 0.25; tau <= 64.0; tau *= 1.05) {
    double sgg = 0.0, srg = 0.0;
    for (std::size_t i = 0; i < rho.size(); ++i) {
      const double g = std::exp(-at[i] / tau);
      sgg += g * g;
      srg += rho[i] * g;
    }
    const double c = std::clamp(srg / sgg, 0.0, 1.0);
    double sse = 0.0;
    for (std::size_t i = 0; i < rho.size(); ++i) {
      const double r = rho[i] - c * std::exp(-at[i] / tau);
      sse += r * r;
    }
    if (sse < best) {
      best = sse;
      *fraction = c;
      *time_s = tau;
    }
  }
}

}  // namespace

void ApplyMrclamNoiseFit(const MrclamNoiseFit& fit, double sensor_scale, double motion_scale,
                         bool use_correlation, bool turn_split, BeaconSensorParams* sensor,
                         MotionModelParams* motion) {
  sensor->correlation = use_correlation ? fit.correlation : SightingCorrelation{};
  sensor->range_sigma_m = fit.range_sigma_per_m * sensor_scale;
  sensor->range_sigma_per_m = sensor->bearing_sigma_per_m = sensor->heading_sigma_per_m = 0.0;
  sensor->sigma_grows_with_range = true;
  sensor->sigma_min_range_m = 1.0;
  sensor->range_bias_m = fit.range_bias_m;
  sensor->bearing_sigma_rad = fit.bearing_sigma_rad * sensor_scale;
  sensor->bearing_grows_with_range = false;
  sensor->bearing_bias_rad = fit.bearing_bias_rad;
  sensor->use_orientation = false;
  const double eps = std::clamp(fit.range_outlier_fraction, 1e-4, 0.5);
  const double density_ratio = eps / (1.0 - eps) * std::sqrt(2.0 * 3.141592653589793) *
                               sensor->range_sigma_m * 3.0 / std::max(sensor->max_range_m, 1.0);
  sensor->loglik_floor = std::clamp(std::log(density_ratio), -12.5, -2.0);
  motion->rate = turn_split ? fit.odometry_turn_split : fit.odometry;
  motion->rate.q_v_m2ps *= motion_scale;
  motion->rate.q_w_rad2ps *= motion_scale;
  motion->rate.q_w_per_rad *= motion_scale;
}

namespace {

// The Vicon heading rate of a recording on a grid of kRateDt over the span the odometry and the
// Vicon share (1 s in from either end): central differences of the unwrapped, interpolated
// heading, then a 0.2 s moving average (samples i-5 .. i+4; 0 within 5 samples of either end).
constexpr double kRateDt = 0.02;
struct ViconRateSeries {
  std::vector<double> t, rate;
  const MrclamRecording* rec;
};

std::optional<ViconRateSeries> ViconTurnRate(const MrclamRecording* rec) {
  const auto& gt = rec->truth;
  const double lo = std::max(gt.front().time_s, rec->odometry.front().time_s) + 1.0;
  const double hi = std::min(gt.back().time_s, rec->odometry.back().time_s) - 1.0;
  if (!(hi > lo + 10.0)) return std::nullopt;
  ViconRateSeries s{{}, {}, rec};
  std::vector<double> heading;
  std::size_t j = 0;
  double unwrap = 0.0, last = gt.front().heading_rad;
  std::vector<double> unwrapped(gt.size());
  for (std::size_t i = 0; i < gt.size(); ++i) {
    unwrap += AngleDiff(gt[i].heading_rad, last);
    last = gt[i].heading_rad;
    unwrapped[i] = gt.front().heading_rad + unwrap;
  }
  for (double t = lo; t < hi; t += kRateDt) {
    while (j + 1 < gt.size() && gt[j + 1].time_s < t) ++j;
    const double u = (t - gt[j].time_s) / std::max(gt[j + 1].time_s - gt[j].time_s, 1e-9);
    s.t.push_back(t);
    heading.push_back(unwrapped[j] + u * (unwrapped[j + 1] - unwrapped[j]));
  }
  const std::size_t n = heading.size();
  std::vector<double> rate(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) rate[i] = (heading[i + 1] - heading[i - 1]) / (2 * kRateDt);
  s.rate.assign(n, 0.0);
  for (std::size_t i = 5; i + 5 < n; ++i) {
    double sum = 0.0;
    for (std::size_t k = i - 5; k < i + 5; ++k) sum += rate[k];
    s.rate[i] = sum / 10.0;
  }
  return s;
}

// Mean square residual of rate against a * model (a by least squares), over i in [5, n - 5);
// accumulates into *mse_sum and *count.
void AddScaledResidual(const std::vector<double>& rate, const std::vector<double>& model,
                       double* mse_sum, std::size_t* count) {
  const std::size_t n = rate.size();
  if (n < 11) return;
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 5; i + 5 < n; ++i) {
    sxy += rate[i] * model[i];
    sxx += model[i] * model[i];
  }
  const double a = sxx > 0.0 ? sxy / sxx : 1.0;
  for (std::size_t i = 5; i + 5 < n; ++i) *mse_sum += (rate[i] - a * model[i]) * (rate[i] - a * model[i]);
  *count += n - 10;
}

}  // namespace

double FitMrclamOdometryDelay(const std::vector<const MrclamRecording*>& recordings) {
  std::vector<ViconRateSeries> series;
  for (const MrclamRecording* rec : recordings)
    if (auto s = ViconTurnRate(rec)) series.push_back(std::move(*s));
  double best = 0.0, best_mse = INFINITY;
  for (int step = 0; step <= 50; ++step) {
    const double delay = 0.01 * step;
    double mse = 0.0;
    std::size_t count = 0;
    for (const ViconRateSeries& s : series) {
      const auto& od = s.rec->odometry;
      std::vector<double> w(s.t.size());
      std::size_t j = 0;
      for (std::size_t i = 0; i < s.t.size(); ++i) {  // the odometry row in force at t - delay
        while (j + 1 < od.size() && od[j + 1].time_s <= s.t[i] - delay) ++j;
        w[i] = od[j].w_radps;
      }
      double sxy = 0.0, sxx = 0.0;
      for (std::size_t i = 0; i < w.size(); ++i) {
        sxy += s.rate[i] * w[i];
        sxx += w[i] * w[i];
      }
      const double a = sxx > 0.0 ? sxy / sxx : 1.0;
      for (std::size_t i = 0; i < w.size(); ++i) mse += (s.rate[i] - a * w[i]) * (s.rate[i] - a * w[i]);
      count += w.size();
    }
    if (count > 0 && mse / static_cast<double>(count) < best_mse) {
      best_mse = mse / static_cast<double>(count);
      best = delay;
    }
  }
  return best;
}

MrclamOdometryResponse FitMrclamOdometryResponse(
    const std::vector<const MrclamRecording*>& recordings) {
  // The model on a fine grid of half the rate grid's spacing, from kMaxDelay before the rate
  // grid's first time, so that a delay of m fine steps is an index shift.
  constexpr double kFine = 0.5 * kRateDt;
  constexpr int kMaxDelaySteps = 50, kMaxTauSteps = 30;  // 0.5 s, 0.3 s
  std::vector<ViconRateSeries> series;
  std::vector<std::vector<double>> command;  // per series, the w in force on the fine grid
  for (const MrclamRecording* rec : recordings) {
    auto s = ViconTurnRate(rec);
    if (!s) continue;
    const auto& od = rec->odometry;
    const std::size_t n_fine = 2 * s->t.size() + kMaxDelaySteps + 1;
    std::vector<double> u(n_fine);
    std::size_t j = 0;
    for (std::size_t f = 0; f < n_fine; ++f) {
      const double t = s->t.front() - kMaxDelaySteps * kFine + static_cast<double>(f) * kFine;
      while (j + 1 < od.size() && od[j + 1].time_s <= t) ++j;
      u[f] = od[j].w_radps;
    }
    series.push_back(std::move(*s));
    command.push_back(std::move(u));
  }
  // For one time constant, each series' model (the lag's response, then the Vicon rate's moving
  // average on the rate grid's stride) on the fine grid.
  auto smoothed_response = [&](double tau) {
    std::vector<std::vector<double>> out;
    const double a = tau > 0.0 ? 1.0 - std::exp(-kFine / tau) : 1.0;
    for (const std::vector<double>& u : command) {
      std::vector<double> y(u.size());
      double v = u.front();
      for (std::size_t f = 0; f < u.size(); ++f) {
        y[f] = v;  // the response at the sample (the command in force since the previous one)
        v += a * (u[f] - v);
      }
      if (tau <= 0.0) y = u;
      std::vector<double> m(u.size(), 0.0);
      for (std::size_t f = 10; f + 8 < u.size(); ++f) {
        double sum = 0.0;
        for (std::size_t k = f - 10; k <= f + 8; k += 2) sum += y[k];
        m[f] = sum / 10.0;
      }
      out.push_back(std::move(m));
    }
    return out;
  };
  auto mse_of = [&](const std::vector<std::vector<double>>& smoothed, int delay_steps) {
    double sum = 0.0;
    std::size_t count = 0;
    std::vector<double> model;
    for (std::size_t k = 0; k < series.size(); ++k) {
      const std::size_t n = series[k].t.size();
      model.assign(n, 0.0);
      for (std::size_t i = 0; i < n; ++i)
        model[i] = smoothed[k][2 * i + static_cast<std::size_t>(kMaxDelaySteps - delay_steps)];
      AddScaledResidual(series[k].rate, model, &sum, &count);
    }
    return count > 0 ? sum / static_cast<double>(count) : INFINITY;
  };
  // Coarse grid (0.02 s in both), then the 0.01 s neighbours of its best point.
  MrclamOdometryResponse best;
  double best_mse = INFINITY;
  int best_d = 0, best_t = 0;
  auto consider = [&](int tau_steps, const std::vector<int>& delays) {
    const auto smoothed = smoothed_response(0.01 * tau_steps);
    for (int d : delays) {
      if (d < 0 || d > kMaxDelaySteps) continue;
      const double mse = mse_of(smoothed, d);
      if (mse < best_mse) {
        best_mse = mse;
        best_d = d;
        best_t = tau_steps;
      }
    }
  };
  std::vector<int> coarse;
  for (int d = 0; d <= kMaxDelaySteps; d += 2) coarse.push_back(d);
  for (int t = 0; t <= kMaxTauSteps; t += 2) consider(t, coarse);
  const int cd = best_d, ct = best_t;
  for (int t = std::max(ct - 1, 0); t <= std::min(ct + 1, kMaxTauSteps); ++t)
    consider(t, {cd - 1, cd, cd + 1});
  best.delay_s = 0.01 * best_d;
  best.time_constant_s = 0.01 * best_t;
  return best;
}

double FitMrclamSightingDelay(const std::vector<const MrclamRecording*>& recordings) {
  double best = 0.0, best_mse = INFINITY;
  for (int step = 0; step <= 15; ++step) {
    const double delay = 0.01 * step;
    double ss = 0.0;
    std::size_t n = 0;
    for (const MrclamRecording* rec : recordings) {
      for (const MrclamMeasurementRow& m : rec->measurements) {
        const auto it = rec->subject_of_barcode.find(m.barcode);
        if (it == rec->subject_of_barcode.end() || it->second <= 5) continue;
        const MrclamLandmark* l = nullptr;
        for (const MrclamLandmark& c : rec->landmarks)
          if (c.subject == it->second) l = &c;
        const auto pose = InterpolateTruth(rec->truth, m.time_s - delay, 0.5);
        if (l == nullptr || !pose) continue;
        const double e = AngleDiff(m.bearing_rad, std::atan2(l->y_m - pose->y_m, l->x_m - pose->x_m) -
                                                      pose->heading_rad);
        if (std::abs(e) >= 0.1) continue;
        ss += e * e;
        ++n;
      }
    }
    if (n > 0 && ss / static_cast<double>(n) < best_mse) {
      best_mse = ss / static_cast<double>(n);
      best = delay;
    }
  }
  return best;
}

namespace {

double SampleSpread(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  double m = 0.0, ss = 0.0;
  for (double x : v) m += x / static_cast<double>(v.size());
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

// MrclamNoiseFit::range_offset_spread_m and range_scale_spread (see there). true_r: max(true
// range, 1 m) of each sighting, as in the fit (the 1 m floor only matters below 1 m).
void FitRangeCalibrationSpread(const std::vector<SightingKey>& keys, const std::vector<double>& er,
                               const std::vector<double>& true_r, double bias, double sigma_per_m,
                               std::size_t runs, MrclamNoiseFit* fit) {
  std::vector<bool> in(er.size());
  double centre = 0.0;
  std::size_t n_in = 0;
  for (std::size_t i = 0; i < er.size(); ++i) {
    in[i] = std::abs(er[i] - bias) <= 3.0 * sigma_per_m * true_r[i];
    if (in[i]) {
      centre += true_r[i];
      ++n_in;
    }
  }
  if (n_in == 0) return;
  centre /= static_cast<double>(n_in);
  fit->range_centre_m = centre;
  std::vector<double> offsets, scales;
  for (std::size_t run = 0; run < runs; ++run) {
    // Least squares of e - bias on (1, r - centre) over this run's inliers.
    double n = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
    for (std::size_t i = 0; i < er.size(); ++i) {
      if (!in[i] || keys[i].run != run) continue;
      const double x = true_r[i] - centre, y = er[i] - bias;
      n += 1.0;
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
    }
    const double det = n * sxx - sx * sx;
    if (n < 20.0 || det <= 0.0) continue;
    scales.push_back((n * sxy - sx * sy) / det);
    offsets.push_back((sy - scales.back() * sx) / n);
  }
  fit->range_offset_spread_m = SampleSpread(offsets);
  fit->range_scale_spread = SampleSpread(scales);
}

// MrclamNoiseFit::v_scale_spread, w_scale_spread, turn_per_m_spread (see there).
void FitOdometrySpread(const std::vector<Window>& windows, double window_s, std::size_t runs,
                       MrclamNoiseFit* fit) {
  std::vector<double> v_scale, w_scale, turn_per_m;
  for (std::size_t run = 0; run < runs; ++run) {
    std::vector<Window> own;
    for (const Window& w : windows)
      if (w.run == run) own.push_back(w);
    if (own.size() < 20) continue;
    VelocityOdometryNoise q, split;
    OdometryCorrelation slow;
    FitOdometry(own, window_s, &q, &split, &slow);
    v_scale.push_back(q.v_scale);
    w_scale.push_back(q.w_scale);
    turn_per_m.push_back(q.turn_per_m);
  }
  fit->v_scale_spread = SampleSpread(v_scale);
  fit->w_scale_spread = SampleSpread(w_scale);
  fit->turn_per_m_spread = SampleSpread(turn_per_m);
}

}  // namespace

MrclamNoiseFit FitMrclamNoise(const std::vector<const PlanarRun*>& runs,
                              const std::vector<int>& subjects, const BeaconMap& map,
                              double window_s) {
  MrclamNoiseFit fit;
  fit.subjects = subjects;
  fit.odometry_window_s = window_s;
  std::vector<double> er, en, eb, rr;
  std::vector<SightingKey> keys;
  std::vector<Window> windows;
  for (std::size_t run_index = 0; run_index < runs.size(); ++run_index) {
    const PlanarRun* run = runs[run_index];
    for (const PlanarStep& s : run->steps) {
      if (!s.reference_valid) continue;
      for (std::uint32_t k = 0; k < s.sighting_count; ++k) {
        const BeaconSighting& z = run->sightings[s.first_sighting + k];
        const Beacon* b = map.Find(z.id);
        if (b == nullptr) continue;
        const double dx = b->pose.x_m - s.reference.x_m, dy = b->pose.y_m - s.reference.y_m;
        const double r = std::hypot(dx, dy);
        const double r_obs = std::hypot(z.x_m, z.y_m);
        er.push_back(r_obs - r);
        rr.push_back(std::max(r, 1.0));
        eb.push_back(AngleDiff(std::atan2(z.y_m, z.x_m),
                               std::atan2(dy, dx) - s.reference.heading_rad));
        keys.push_back({run_index, z.id, s.time_s});
      }
    }
    // Odometry windows: from step k to the first step at least window_s later.
    const auto& st = run->steps;
    std::size_t j = 0;
    for (std::size_t k = 0; k < st.size(); k = j) {
      j = k;
      while (j + 1 < st.size() && st[j].time_s - st[k].time_s < window_s) ++j;
      if (j == k || st[j].time_s - st[k].time_s < window_s) break;
      // Only windows of about window_s (not across a long odometry gap) with truth at both ends.
      if (st[j].time_s - st[k].time_s > 1.5 * window_s) continue;
      if (!st[k].reference_valid || !st[j].reference_valid) continue;
      const Pose2& a = st[k].reference;
      const Pose2& b = st[j].reference;
      const double dh = AngleDiff(b.heading_rad, a.heading_rad), hm = a.heading_rad + 0.5 * dh;
      windows.push_back({std::cos(hm) * (b.x_m - a.x_m) + std::sin(hm) * (b.y_m - a.y_m), dh,
                         &st[k], &st[j], run_index});
    }
  }
  fit.sightings = er.size();
  if (er.size() >= 20) {
    fit.range_bias_m = MedianOrZero(er);
    for (std::size_t i = 0; i < er.size(); ++i) en.push_back((er[i] - fit.range_bias_m) / rr[i]);
    fit.range_sigma_per_m = RobustSigma(en, MedianOrZero(en));
    std::size_t out_r = 0;
    std::vector<double> abs_er(er.size());
    for (std::size_t i = 0; i < er.size(); ++i) {
      out_r += std::abs(en[i]) > 3.0 * fit.range_sigma_per_m ? 1 : 0;
      abs_er[i] = std::abs(er[i]);
    }
    fit.range_outlier_fraction = static_cast<double>(out_r) / static_cast<double>(er.size());
    fit.range_p90_abs_m = Quantile(abs_er, 0.9);
    FitRangeCalibrationSpread(keys, er, rr, fit.range_bias_m, fit.range_sigma_per_m, runs.size(),
                              &fit);
    fit.bearing_bias_rad = MedianOrZero(eb);
    fit.bearing_sigma_rad = RobustSigma(eb, fit.bearing_bias_rad);
    std::size_t out_b = 0;
    for (double e : eb) out_b += std::abs(e - fit.bearing_bias_rad) > 3.0 * fit.bearing_sigma_rad;
    fit.bearing_outlier_fraction = static_cast<double>(out_b) / static_cast<double>(eb.size());
    std::vector<double> eb_centred(eb.size());
    for (std::size_t i = 0; i < eb.size(); ++i) eb_centred[i] = eb[i] - fit.bearing_bias_rad;
    FitCorrelation(keys, en, fit.range_sigma_per_m, &fit.correlation.range_fraction,
                   &fit.correlation.range_time_s);
    FitCorrelation(keys, eb_centred, fit.bearing_sigma_rad, &fit.correlation.bearing_fraction,
                   &fit.correlation.bearing_time_s);
  }
  fit.windows = windows.size();
  if (windows.size() >= 20) {
    FitOdometry(windows, window_s, &fit.odometry, &fit.odometry_turn_split,
                &fit.odometry_correlation);
    FitOdometrySpread(windows, window_s, runs.size(), &fit);
  }
  return fit;
}

MrclamNoiseFit CalibrateMrclam(const std::vector<const MrclamRecording*>& recordings,
                               const std::vector<int>& subjects, MrclamRunOptions options) {
  if (options.odometry_time_constant_s < 0.0) {
    const MrclamOdometryResponse response = FitMrclamOdometryResponse(recordings);
    options.odometry_time_constant_s = response.time_constant_s;
    if (options.odometry_delay_s < 0.0) options.odometry_delay_s = response.delay_s;
  }
  if (options.odometry_delay_s < 0.0) options.odometry_delay_s = FitMrclamOdometryDelay(recordings);
  if (options.sighting_delay_s < 0.0) options.sighting_delay_s = FitMrclamSightingDelay(recordings);
  std::vector<PlanarRun> runs;
  runs.reserve(recordings.size());
  for (const MrclamRecording* rec : recordings) runs.push_back(BuildMrclamRun(*rec, options));
  std::vector<const PlanarRun*> ptrs;
  for (const PlanarRun& r : runs) ptrs.push_back(&r);
  MrclamNoiseFit fit = FitMrclamNoise(ptrs, subjects, MrclamBeaconMap(*recordings.front()));
  fit.odometry_delay_s = options.odometry_delay_s;
  fit.sighting_delay_s = options.sighting_delay_s;
  fit.odometry_time_constant_s = options.odometry_time_constant_s;
  return fit;
}

std::string MrclamNoiseFit::Describe() const {
  std::string robots;
  for (int n : subjects) robots += (robots.empty() ? "" : ",") + std::to_string(n);
  const VelocityOdometryNoise& q = odometry;
  char lag[64] = "";
  if (odometry_time_constant_s > 0.0)
    std::snprintf(lag, sizeof lag, " (then a first-order lag of %.2f s)", odometry_time_constant_s);
  char buf[2048];
  std::snprintf(
      buf, sizeof buf,
      "fitted on robot(s) %s: %zu landmark sightings with truth, %zu odometry windows of %.1f s\n"
      "latency: odometry leads the Vicon by %.2f s%s, camera lags by %.2f s\n"
      "range: bias %+.4f m, sigma %.4f m per m of range (at least 1 m), outliers beyond 3 sigma "
      "%.2f%%, 90th percentile |error| %.3f m; robot to robot: offset %.4f m, scale %.4f "
      "(about %.2f m)\n"
      "bearing: bias %+.4f rad, sigma %.4f rad, outliers beyond 3 sigma %.2f%%\n"
      "serial correlation of a landmark's errors: range %.2f exp(-dt / %.1f s), bearing %.2f "
      "exp(-dt / %.1f s)\n"
      "odometry: forward = %.4f v dt %+.4f m per rad turned, q_v %.3g m2/s; turn = %.4f w dt "
      "%+.4f rad per m driven, q_w %.3g rad2/s (split: %.3g rad2/s + %.3g rad2 per rad turned)\n"
      "serial correlation of the odometry's errors between %.1f s windows (the simulator's): "
      "forward %.2f exp(-dt / %.1f s), turn %.2f exp(-dt / %.1f s)\n"
      "odometry robot to robot: v_scale %.4f, w_scale %.4f, turn_per_m %.4f rad/m\n",
      robots.c_str(), sightings, windows, odometry_window_s, odometry_delay_s, lag,
      sighting_delay_s,
      range_bias_m, range_sigma_per_m, 100.0 * range_outlier_fraction, range_p90_abs_m,
      range_offset_spread_m, range_scale_spread, range_centre_m,
      bearing_bias_rad, bearing_sigma_rad, 100.0 * bearing_outlier_fraction,
      correlation.range_fraction, correlation.range_time_s, correlation.bearing_fraction,
      correlation.bearing_time_s, q.v_scale,
      q.forward_per_rad, q.q_v_m2ps, q.w_scale, q.turn_per_m, q.q_w_rad2ps,
      odometry_turn_split.q_w_rad2ps, odometry_turn_split.q_w_per_rad, odometry_window_s,
      odometry_correlation.forward_fraction, odometry_correlation.forward_time_s,
      odometry_correlation.turn_fraction, odometry_correlation.turn_time_s, v_scale_spread,
      w_scale_spread, turn_per_m_spread);
  return buf;
}

}  // namespace mcb
