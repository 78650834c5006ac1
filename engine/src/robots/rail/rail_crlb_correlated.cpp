// Rail world bound with correlated sensor errors (rail_crlb.h, RailCorrelatedWorldBound): the
// covariance-form recursion of rail_crlb.cpp (Tichavsky, Muravchik and Nehorai (1998), Eq. (21))
// on the state augmented by the sensors' shared errors (rail_error_states.h).
//
// Written for speed with the bits of the two-state filter's predict (RailPredictDecayed) and the
// error states' (rail_error_states.cpp), entry for entry: the covariance is kept as a full
// symmetric square (every update writes P[a][e] and P[e][a] the same value), so a column of P is
// the row of the same index and every loop below runs along rows, which the compiler vectorises;
// the products PHt[a] PHt[e] are the same in either order, so the square's two halves stay equal.
// Per sensor, its slope, sigma and 1 / information come as columns per block of steps (one pass
// over the block's delayed positions). RailCrlb tests compare with the generic recursion.
#include <algorithm>
#include <cmath>

#include "mcb/core/nan.h"
#include "mcb/robots/rail/rail_crlb.h"
#include "mcb/robots/rail/rail_error_states.h"
#include "robots/rail/rail_error_states_n.h"

namespace mcb {

namespace {

// Rows padded to whole groups of four entries (rail_detail::V4d, rail_error_states_n.h); the
// padding's entries are never read into the first kN.
template <int kN>
struct alignas(64) BoundCovariance {
  static constexpr int kW = (kN + 3) / 4;
  std::array<std::array<double, 4 * kW>, kN> P{};
};

// P <- F P F' + Q of rail_error_states.h (the [x, e] block as RailPredictDecayed with the
// velocity state, the error states' rows scaled by r_j): the same expressions in the same order.
template <int kN>
MCB_KERNEL_INLINE void PredictBound(BoundCovariance<kN>* cov, double speed_mps, double dt_s, double a,
                         const RailProcessNoise& q, const double* r, const double* c) {
  auto& P = cov->P;
  const double cv = q.proportional ? speed_mps : 1.0;
  const double cdt = cv * dt_s;
  for (int j = 2; j < kN; ++j) {
    const double rj = r[j - 2];
    const double p0 = P[0][j], p1 = P[1][j];
    P[0][j] = P[j][0] = (p0 + cdt * p1) * rj;
    P[1][j] = P[j][1] = a * p1 * rj;
    for (int i = 2; i <= j; ++i) {
      const double v = r[i - 2] * rj * P[i][j] + (i == j ? c[j - 2] * (1.0 - rj * rj) : 0.0);
      P[i][j] = P[j][i] = v;
    }
  }
  const double p00 = P[0][0] + 2 * cdt * P[0][1] + cdt * cdt * P[1][1];
  const double p01 = a * (P[0][1] + cdt * P[1][1]);
  const double p11 = a * a * P[1][1];
  P[0][0] = p00 + (q.q_m2_per_s + q.q_m2_per_m * std::abs(speed_mps)) * dt_s;
  P[0][1] = P[1][0] = p01;
  P[1][1] = p11 + q.sigma_e_mps * q.sigma_e_mps * (1 - a * a);
}

// One reading: H = [h0, h1, 0.., sigma at jb (jb < 0: none)], P <- P - P H' H P / (H P H' + 1/w).
template <int kN, bool kHasState>
MCB_KERNEL_INLINE void UpdateBound(BoundCovariance<kN>* cov, double h0, double h1, int jb, double sigma,
                        double inv_w) {
  using rail_detail::Load4;
  using rail_detail::Store4;
  constexpr int kW = BoundCovariance<kN>::kW;
  auto& P = cov->P;
  alignas(32) std::array<double, 4 * kW> PHt;
  const double* r0 = P[0].data();
  const double* r1 = P[1].data();
  if constexpr (kHasState) {
    const double* rb = P[static_cast<std::size_t>(jb)].data();
    for (int w = 0; w < kW; ++w)
      Store4(&PHt[4 * w], Load4(r0 + 4 * w) * h0 + Load4(r1 + 4 * w) * h1 + Load4(rb + 4 * w) * sigma);
  } else {
    for (int w = 0; w < kW; ++w)
      Store4(&PHt[4 * w], Load4(r0 + 4 * w) * h0 + Load4(r1 + 4 * w) * h1 + 0.0);
  }
  const double S = h0 * PHt[0] + h1 * PHt[1] +
                   (kHasState ? sigma * PHt[static_cast<std::size_t>(jb)] : 0.0) + inv_w;
  for (int a = 0; a < kN; ++a) {
    const double pa = PHt[static_cast<std::size_t>(a)];
    double* row = P[static_cast<std::size_t>(a)].data();
    for (int w = 0; w < kW; ++w) Store4(row + 4 * w, Load4(row + 4 * w) - pa * Load4(&PHt[4 * w]) / S);
  }
}

template <int kN>
MCB_KERNEL_INLINE void CorrelatedBoundBody(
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
  const std::size_t n_sensors = std::min<std::size_t>(models.sensors.size(), kRailSensorCount);
  std::array<int, kRailSensorCount> state_of{};
  std::array<double, kRailSensorCount> c{}, L{};
  int states = 0;
  for (std::size_t i = 0; i < n_sensors; ++i) {
    const RailSensorModel& s = models.sensors[i];
    state_of[i] = -1;
    if (s.corr_fraction > 0.0 && s.corr_length_m > 0.0) {
      state_of[i] = states;
      c[static_cast<std::size_t>(states)] = s.corr_fraction;
      L[static_cast<std::size_t>(states)] = s.corr_length_m;
      ++states;
    }
  }
  // The prior of AugmentRailBelief: Var x, Var e, Var b_j = c_j, uncorrelated.
  BoundCovariance<kN> cov;
  cov.P[0][0] = initial_sigma_m * initial_sigma_m;
  cov.P[1][1] = q.sigma_e_mps * q.sigma_e_mps;
  for (int j = 0; j < states && 2 + j < kN; ++j)
    cov.P[static_cast<std::size_t>(2 + j)][static_cast<std::size_t>(2 + j)] = c[static_cast<std::size_t>(j)];
  // Per block of steps and sensor: the slope h'(x_d), sigma(x_d) and 1 / w, w the white part's
  // information (1 - outlier_rate) / (sigma^2 (1 - c_j)); NaN where the reading carries none
  // (a non-finite slope, w <= 0).
  constexpr std::size_t kBlock = 256;
  std::array<std::array<double, kBlock>, kRailSensorCount> slope, sig, inv_w;
  std::array<double, kRailSensorCount> r{};
  for (std::size_t k0 = 0; k0 < n; k0 += kBlock) {
    const std::size_t len = std::min(kBlock, n - k0);
    for (std::size_t i = 0; i < n_sensors; ++i) {
      const RailSensorModel& s = models.sensors[i];
      const double* xs = delayed_truth[i] + k0;
      s.JacobianXColumn(xs, slope[i].data(), len);
      s.SigmaColumn(xs, sig[i].data(), len);
      const int j = state_of[i];
      const double white = j >= 0 ? 1.0 - c[static_cast<std::size_t>(j)] : 1.0;
      const double keep = 1.0 - s.outlier_rate;
      for (std::size_t b = 0; b < len; ++b) {  // vectorised: the same IEEE operations per entry
        const double w = keep / (sig[i][b] * sig[i][b] * white);
        inv_w[i][b] = std::isfinite(slope[i][b]) && w > 0.0 ? 1.0 / w : kNaN;
      }
    }
    for (std::size_t bk = 0; bk < len; ++bk) {
      const std::size_t k = k0 + bk;
      if (k > 0 && k - 1 < speed_mps.size() && speed_mps[k - 1] == 0.0) {  // at rest: held
        out[k].position_sigma_m = std::sqrt(std::max(0.0, cov.P[0][0]));
        continue;
      }
      if (k > 0) {
        for (std::size_t i = 0; i < n_sensors; ++i) {
          const int j = state_of[i];
          if (j < 0) continue;
          const double* xd = delayed_truth[i];
          r[static_cast<std::size_t>(j)] = std::exp(-std::abs(xd[k] - xd[k - 1]) / L[static_cast<std::size_t>(j)]);
        }
        const double s = k - 1 < speed_mps.size() ? speed_mps[k - 1] : 0.0;
        PredictBound<kN>(&cov, s, time_s[k] - time_s[k - 1], decay[k - 1], q, r.data(), c.data());
      }
      const double cs = DriftScale(m, k < speed_mps.size() ? speed_mps[k] : 0.0);
      for (std::size_t i = 0; i < n_sensors; ++i) {
        const double iw = inv_w[i][bk];
        if (std::isnan(iw)) continue;
        const double sl = slope[i][bk], sigma = sig[i][bk];
        const double h0 = sl, h1 = -models.sensors[i].delay_s * cs * sl;
        const int j = state_of[i];
        if (j >= 0 && 2 + j < kN)
          UpdateBound<kN, true>(&cov, h0, h1, 2 + j, sigma, iw);
        else
          UpdateBound<kN, false>(&cov, h0, h1, -1, sigma, iw);
      }
      out[k].position_sigma_m = std::sqrt(std::max(0.0, cov.P[0][0]));
    }
  }
}

// The body compiled for baseline x86-64 and for AVX2 (four entries of a row per operation;
// core/simd_dispatch.h: the same bits, IEEE operations only). The AVX-512 level runs the AVX2
// variant.
using CorrelatedBoundFn = void(const std::vector<double>&, const std::vector<double>&,
                               const RailModels&, double, const std::vector<double>&,
                               const std::vector<double>&,
                               const std::array<const double*, kRailSensorCount>&,
                               std::vector<StepBound>&);
template <int kN>
void CorrelatedBoundBaseline(const std::vector<double>& time_s, const std::vector<double>& truth_m,
                             const RailModels& models, double initial_sigma_m,
                             const std::vector<double>& speed_mps, const std::vector<double>& decay,
                             const std::array<const double*, kRailSensorCount>& delayed_truth,
                             std::vector<StepBound>& out) {
  CorrelatedBoundBody<kN>(time_s, truth_m, models, initial_sigma_m, speed_mps, decay, delayed_truth, out);
}
template <int kN>
MCB_TARGET_AVX2 void CorrelatedBoundAvx2(
    const std::vector<double>& time_s, const std::vector<double>& truth_m, const RailModels& models,
    double initial_sigma_m, const std::vector<double>& speed_mps, const std::vector<double>& decay,
    const std::array<const double*, kRailSensorCount>& delayed_truth, std::vector<StepBound>& out) {
  CorrelatedBoundBody<kN>(time_s, truth_m, models, initial_sigma_m, speed_mps, decay, delayed_truth, out);
}
template <int kN>
void CorrelatedBoundN(const std::vector<double>& time_s, const std::vector<double>& truth_m,
                      const RailModels& models, double initial_sigma_m,
                      const std::vector<double>& speed_mps, const std::vector<double>& decay,
                      const std::array<const double*, kRailSensorCount>& delayed_truth,
                      std::vector<StepBound>& out) {
  simd::Dispatch<CorrelatedBoundFn>(&CorrelatedBoundBaseline<kN>, &CorrelatedBoundAvx2<kN>,
                                    &CorrelatedBoundAvx2<kN>, time_s, truth_m, models,
                                    initial_sigma_m, speed_mps, decay, delayed_truth, out);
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
