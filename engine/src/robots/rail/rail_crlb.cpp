// Rail world bound (the model: rail_crlb.h). Recursion: Tichavsky, Muravchik and Nehorai (1998),
// Eq. (21), in the covariance form of stats/pcrlb.h; Gauss-Markov discretisation: Gelb, "Applied
// Optimal Estimation" (1974), 3.8.
#include "mcb/robots/rail/rail_crlb.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "mcb/core/nan.h"

namespace mcb {

std::vector<StepBound> RailSimulatorBound(const std::vector<double>& time_s,
                                          const std::vector<double>& truth_m, const RailModels& models,
                                          double initial_sigma_m,
                                          const std::vector<double>& speed_mps,
                                          const std::vector<double>* decay,
                                          const std::array<const double*, kRailSensorCount>*
                                              delayed_truth) {
  // Pcrlb<2>'s Predict and AddInformation written out for the 2x2 case (p00, p01, p11), with the
  // delayed positions found by a forward scan (the times increase): the bound runs in every
  // simulated rail trial, and the generic form cost a third of an EKF trial. Same arithmetic
  // (rail_crlb_test.cpp checks it against the Kalman filter).
  const RailMotionModel& m = models.motion;
  const std::size_t n = std::min(time_s.size(), truth_m.size());
  std::vector<StepBound> out(n);
  if (n == 0) return out;
  // The drift model of rail_models.h: speed s + c e, c = DriftScale(m, s).
  const double tau = std::max(m.gm_tau_s, 1e-6), gm_var = DriftSigma(m) * DriftSigma(m);

  double p00 = initial_sigma_m * initial_sigma_m, p01 = 0.0, p11 = gm_var;
  std::array<std::size_t, kRailSensorCount> next{};  // per sensor: first index with time > t - delay
  double last_dt = -1.0, a = 1.0;
  // In blocks of steps: per sensor, the delayed positions, then the slope and sigma there as
  // columns (vectorised), then the recursion over the block's steps.
  constexpr std::size_t kBlock = 256;
  const std::size_t n_sensors = std::min<std::size_t>(models.sensors.size(), kRailSensorCount);
  // Per sensor and step: the slope h'(x(t - delay)) and 1 / w, w the reading's information
  // (1 - outlier_rate) / sigma^2; NaN where the reading carries none (a non-finite slope, w <= 0).
  std::array<std::array<double, kBlock>, kRailSensorCount> slope, inv_info;
  std::array<double, kBlock> xd, sigma;
  std::array<double, kRailSensorCount> delay{};
  for (std::size_t i = 0; i < n_sensors; ++i) delay[i] = models.sensors[i].delay_s;
  for (std::size_t k0 = 0; k0 < n; k0 += kBlock) {
    const std::size_t len = std::min(kBlock, n - k0);
    for (std::size_t i = 0; i < n_sensors; ++i) {
      const RailSensorModel& s = models.sensors[i];
      const double* xs = xd.data();
      if (delayed_truth != nullptr) xs = (*delayed_truth)[i] + k0;
      for (std::size_t b = 0; b < len && delayed_truth == nullptr; ++b) {
        const std::size_t k = k0 + b;
        xd[b] = truth_m[k];
        if (s.delay_s > 0) {  // InterpolateAt (calib/delay.h) with a forward scan
          const double t = time_s[k] - s.delay_s;
          std::size_t& j = next[i];
          while (j < n && time_s[j] <= t) ++j;
          if (t <= time_s.front()) {
            xd[b] = truth_m.front();
          } else if (t >= time_s[n - 1]) {
            xd[b] = truth_m[n - 1];
          } else {
            const double u = (t - time_s[j - 1]) / (time_s[j] - time_s[j - 1]);
            xd[b] = truth_m[j - 1] + u * (truth_m[j] - truth_m[j - 1]);
          }
        }
      }
      s.JacobianXColumn(xs, slope[i].data(), len);
      s.SigmaColumn(xs, sigma.data(), len);
      const double keep = 1.0 - s.outlier_rate;
      for (std::size_t b = 0; b < len; ++b) {  // vectorised: the same IEEE operations per entry
        const double w = keep / (sigma[b] * sigma[b]);
        inv_info[i][b] = std::isfinite(slope[i][b]) && w > 0.0 ? 1.0 / w : kNaN;
      }
    }
    for (std::size_t b = 0; b < len; ++b) {
      const std::size_t k = k0 + b;
      // At rest (a given speed 0 over the last interval) the world holds still and its readings repeat
      // the previous step's errors (rail_trial.h, hold_at_rest): no noise, no information.
      if (k > 0 && k - 1 < speed_mps.size() && speed_mps[k - 1] == 0.0) {
        out[k].position_sigma_m = std::sqrt(std::max(0.0, p00));
        continue;
      }
      if (k > 0) {
        // x <- x + c dt e + w, e <- a e + v: P <- F P F' + Q, F = [1 c dt; 0 a].
        const double dt = time_s[k] - time_s[k - 1];
        if (decay != nullptr && k - 1 < decay->size()) {
          a = (*decay)[k - 1];
        } else if (dt != last_dt) {
          a = std::exp(-dt / tau);
          last_dt = dt;
        }
        const double s = k - 1 < speed_mps.size() ? speed_mps[k - 1] : 0.0;
        const double cdt = DriftScale(m, s) * dt;
        const double q0 = (m.q_white_m2_per_s + m.q_white_m2_per_m * std::abs(s)) * dt;
        const double q1 = gm_var * (1.0 - a * a);
        const double n00 = p00 + 2.0 * cdt * p01 + cdt * cdt * p11 + q0;
        const double n01 = a * (p01 + cdt * p11);
        p11 = a * a * p11 + q1;
        p00 = n00;
        p01 = n01;
      }
      const double c = DriftScale(m, k < speed_mps.size() ? speed_mps[k] : 0.0);
      for (std::size_t i = 0; i < n_sensors; ++i) {
        const double sl = slope[i][b], rw = inv_info[i][b];
        if (std::isnan(rw)) continue;
        // H = slope [1, -delay c]; P <- P - P H' H P / (H P H' + 1/w).
        const double dc = delay[i] * c;
        const double b0 = sl * (p00 - dc * p01), b1 = sl * (p01 - dc * p11);
        const double hb = sl * (b0 - dc * b1);
        const double inv = 1.0 / (hb + rw);
        p00 -= b0 * b0 * inv;
        p01 -= b0 * b1 * inv;
        p11 -= b1 * b1 * inv;
      }
      out[k].position_sigma_m = std::sqrt(std::max(0.0, p00));
    }
  }
  return out;
}

}  // namespace mcb
