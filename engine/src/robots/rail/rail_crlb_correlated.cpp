// Rail world bound with correlated sensor errors (rail_crlb.h, RailCorrelatedWorldBound): the
// covariance-form recursion of rail_crlb.cpp (Tichavsky, Muravchik and Nehorai (1998), Eq. (21))
// on the state augmented by the sensors' shared errors (rail_error_states.h).
#include <algorithm>
#include <cmath>

#include "mcb/robots/rail/rail_crlb.h"
#include "mcb/robots/rail/rail_error_states.h"

namespace mcb {

namespace {

template <int kN>
void CorrelatedBoundN(
    const std::vector<double>& time_s, const std::vector<double>& truth_m,
    const RailModels& models, double initial_sigma_m, const std::vector<double>& speed_mps,
    const std::vector<double>& decay,
    const std::array<const double*, kRailSensorCount>& delayed_truth, std::vector<StepBound>& out) {
  const RailMotionModel& m = models.motion;
  const std::size_t n = std::min(time_s.size(), truth_m.size());
  // The world's motion as the two-state filter's predict (the same F and Q as rail_crlb.cpp).
  RailProcessNoise q;
  q.velocity_state = true;
  q.q_m2_per_s = m.q_white_m2_per_s;
  q.q_m2_per_m = m.q_white_m2_per_m;
  q.proportional = m.gm_sigma_rel > 0.0;
  q.sigma_e_mps = DriftSigma(m);
  const int n_sensors = static_cast<int>(std::min<std::size_t>(models.sensors.size(), kRailSensorCount));
  std::array<int, kRailSensorCount> state_of{};
  std::array<double, kRailSensorCount> c{}, L{};
  int states = 0;
  for (int i = 0; i < n_sensors; ++i) {
    const RailSensorModel& s = models.sensors[static_cast<std::size_t>(i)];
    state_of[static_cast<std::size_t>(i)] = -1;
    if (s.corr_fraction > 0.0 && s.corr_length_m > 0.0) {
      state_of[static_cast<std::size_t>(i)] = states;
      c[static_cast<std::size_t>(states)] = s.corr_fraction;
      L[static_cast<std::size_t>(states)] = s.corr_length_m;
      ++states;
    }
  }
  RailBelief prior;
  prior.P_m2 = initial_sigma_m * initial_sigma_m;
  prior.P11 = q.sigma_e_mps * q.sigma_e_mps;
  RailErrorStateBelief b = AugmentRailBelief(prior, c.data(), states);
  std::array<double, kRailSensorCount> r{};
  std::array<double, kN> PHt;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0 && k - 1 < speed_mps.size() && speed_mps[k - 1] == 0.0) {  // at rest: held
      out[k].position_sigma_m = std::sqrt(std::max(0.0, b.P[0][0]));
      continue;
    }
    if (k > 0) {
      for (int i = 0; i < n_sensors; ++i) {
        const int j = state_of[static_cast<std::size_t>(i)];
        if (j < 0) continue;
        const double* xd = delayed_truth[static_cast<std::size_t>(i)];
        r[static_cast<std::size_t>(j)] = std::exp(-std::abs(xd[k] - xd[k - 1]) / L[static_cast<std::size_t>(j)]);
      }
      const double s = k - 1 < speed_mps.size() ? speed_mps[k - 1] : 0.0;
      b.mean = {};  // the bound's covariance only: no clamp of a mean
      RailPredictErrorStates(&b, s, time_s[k] - time_s[k - 1], decay[k - 1], q, r.data(), c.data());
    }
    const double cs = DriftScale(m, k < speed_mps.size() ? speed_mps[k] : 0.0);
    for (int i = 0; i < n_sensors; ++i) {
      const RailSensorModel& s = models.sensors[static_cast<std::size_t>(i)];
      const double x = delayed_truth[static_cast<std::size_t>(i)][k];
      const double sl = s.JacobianX(x), sigma = s.Sigma(x);
      const int j = state_of[static_cast<std::size_t>(i)];
      const double white = j >= 0 ? 1.0 - c[static_cast<std::size_t>(j)] : 1.0;
      const double w = (1.0 - s.outlier_rate) / (sigma * sigma * white);
      if (!(std::isfinite(sl) && w > 0.0)) continue;
      // H = [sl, -delay c sl, sigma at b_j]; P <- P - P H' H P / (H P H' + 1/w).
      const double h0 = sl, h1 = -s.delay_s * cs * sl;
      const int jb = j >= 0 ? 2 + j : -1;
      for (int a = 0; a < kN; ++a)
        PHt[static_cast<std::size_t>(a)] = b.P[a][0] * h0 + b.P[a][1] * h1 + (jb >= 0 ? b.P[a][jb] * sigma : 0.0);
      const double S = h0 * PHt[0] + h1 * PHt[1] + (jb >= 0 ? sigma * PHt[static_cast<std::size_t>(jb)] : 0.0) + 1.0 / w;
      for (int a = 0; a < kN; ++a)
        for (int e = 0; e <= a; ++e)
          b.P[a][e] = b.P[e][a] = b.P[a][e] - PHt[static_cast<std::size_t>(a)] * PHt[static_cast<std::size_t>(e)] / S;
    }
    out[k].position_sigma_m = std::sqrt(std::max(0.0, b.P[0][0]));
  }
}

}  // namespace

std::vector<StepBound> RailCorrelatedWorldBound(
    const std::vector<double>& time_s, const std::vector<double>& truth_m,
    const RailModels& models, double initial_sigma_m, const std::vector<double>& speed_mps,
    const std::vector<double>& decay,
    const std::array<const double*, kRailSensorCount>& delayed_truth) {
  const std::size_t n = std::min(time_s.size(), truth_m.size());
  std::vector<StepBound> out(n);
  if (n == 0) return out;
  int states = 0;
  for (const RailSensorModel& s : models.sensors)
    states += s.corr_fraction > 0.0 && s.corr_length_m > 0.0 ? 1 : 0;
  // The state's size as a template argument: unrolled loops, the same arithmetic for every size.
  switch (2 + states) {
    case 2: CorrelatedBoundN<2>(time_s, truth_m, models, initial_sigma_m, speed_mps, decay, delayed_truth, out); break;
    case 3: CorrelatedBoundN<3>(time_s, truth_m, models, initial_sigma_m, speed_mps, decay, delayed_truth, out); break;
    case 4: CorrelatedBoundN<4>(time_s, truth_m, models, initial_sigma_m, speed_mps, decay, delayed_truth, out); break;
    case 5: CorrelatedBoundN<5>(time_s, truth_m, models, initial_sigma_m, speed_mps, decay, delayed_truth, out); break;
    case 6: CorrelatedBoundN<6>(time_s, truth_m, models, initial_sigma_m, speed_mps, decay, delayed_truth, out); break;
    case 7: CorrelatedBoundN<7>(time_s, truth_m, models, initial_sigma_m, speed_mps, decay, delayed_truth, out); break;
    default: CorrelatedBoundN<8>(time_s, truth_m, models, initial_sigma_m, speed_mps, decay, delayed_truth, out); break;
  }
  return out;
}

}  // namespace mcb
