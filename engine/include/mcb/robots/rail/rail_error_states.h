#pragma once
// The rail EKF with the sensors' shared errors as states (RailFilterConfig::sensor_error_state).
// A sensor's standardised error (z - h(x)) / sigma(x) is partly the calibration curve's misfit
// at that position: two readings |dx| apart correlate by c exp(-|dx| / L)
// (robots/rail/calib/error_correlation.h). Written as a state, per sensor with c > 0:
//   z = h(x') + sigma(x') (b + w),   Var[w] = 1 - c,
//   b a Gauss-Markov process in travelled distance: over a step that moves the sensor's reading
//   point by d, b <- r b + sqrt(c (1 - r^2)) n, r = exp(-|d| / L), stationary Var[b] = c
// (Gelb, "Applied Optimal Estimation" (1974), 3.8, with distance in place of time), so the
// readings' correlation is c r as fitted, and a filter that estimates b subtracts the shared
// part instead of averaging it away as independent. d is the modelled displacement |s dt| of
// the step (the filter's prediction of the travel; 0 at rest, where b is held).
// State [x, e, b_1 .. b_m] (m <= kRailSensorCount): the [x, e] block evolves exactly as
// RailPredictDecayed (rail_ekf.h); the b's do not enter the motion.
//   predict  F = blockdiag([1 c dt; 0 a], diag(r_j)), P <- F P F' + blockdiag(Q_xe, c_j (1 - r_j^2))
//   update   H = [h'(x'), 0, .., sigma(x') at b_j, ..], R = sigma^2 (1 - c_j), S = H P H' + R,
//            v = z - h(x') - sigma(x') b_j, gated by v^2/S, K = P H'/S, P <- P - K (P H')'
//            (Thrun et al., "Probabilistic Robotics" (2005), Table 3.3)
// A sensor without a state (c = 0, or j < 0 below) is RailUpdate's reading with R = sigma^2.
#include <algorithm>
#include <array>
#include <cmath>

#include "mcb/robots/rail/rail_ekf.h"

namespace mcb {

struct RailErrorStateBelief {
  static constexpr int kMaxStates = 2 + kRailSensorCount;
  int size = 2;                                          // 2 + the number of error states
  std::array<double, kMaxStates> mean{};                 // x, e, b_1 ..
  std::array<std::array<double, kMaxStates>, kMaxStates> P{};  // symmetric
};

// The [x, e] belief of a RailBelief plus m error states with mean 0, variance c_j, uncorrelated.
RailErrorStateBelief AugmentRailBelief(const RailBelief& b, const double* c, int m);
// Its [x, e] block.
inline RailBelief RailBeliefOf(const RailErrorStateBelief& a) {
  RailBelief b;
  b.x_m = a.mean[0];
  b.e_mps = a.mean[1];
  b.P_m2 = a.P[0][0];
  b.P01 = a.P[0][1];
  b.P11 = a.P[1][1];
  return b;
}

// The predict above; r[j] the step's decay of error state j. `a` as in RailPredictDecayed.
void RailPredictErrorStates(RailErrorStateBelief* b, double speed_mps, double dt_s, double a,
                            const RailProcessNoise& q, const double* r, const double* c);

// One sequential update of sensor `model` whose error state is index j (-1: none) with
// fraction c (its Var[b]); otherwise as RailUpdate (rail_ekf.h): the same range, plausibility
// and gate rules, *nis = v^2 / S on acceptance.
UpdateResult RailUpdateErrorState(RailErrorStateBelief* b, const RailSensorModel& model,
                                  const RailReadingSpan& plausible, double z, double offset_m,
                                  double gate_chi2, int j, double c, double* nis);


namespace rail_detail {
// Two doubles as one vector (GCC/Clang vector extension, as fast_math_inline.h): element-wise
// IEEE operations, the same per element as the scalar ones; SSE2 on baseline x86-64. The loops
// of the updates below run over pairs of a row's entries.
using V2d = double __attribute__((vector_size(16)));
inline V2d Load2(const double* p) {
  V2d v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
inline void Store2(double* p, V2d v) { __builtin_memcpy(p, &v, sizeof v); }
}  // namespace rail_detail

// The same predict and update for a state of kN = b->size entries known at compile time, inline:
// the EKF's default path (two states and one or two error states) calls them per step and
// reading. The arithmetic is the generic functions' (which call these), entry for entry: P is
// kept symmetric (P[i][k] and P[k][i] written the same value), so the column P H' is read along
// rows (P[i][0] = P[0][i]) and the update P <- P - P H' H P / S runs over whole rows, which the
// compiler vectorises; PHt[i] PHt[k] is the same product in either order.
template <int kN>
inline void RailPredictErrorStatesN(RailErrorStateBelief* b, double speed_mps, double dt_s,
                                    double a, const RailProcessNoise& q, const double* r,
                                    const double* c) {
  static_assert(kN >= 2 && kN <= RailErrorStateBelief::kMaxStates);
  auto& P = b->P;
  // Rows of x and e against the error states: F_xe [P_xb; P_eb] diag(r), from the old P.
  const double cv = !q.velocity_state ? 0.0 : (q.proportional ? speed_mps : 1.0);
  const double cdt = cv * dt_s, ae = q.velocity_state ? a : 1.0;
  for (int j = 2; j < kN; ++j) {
    const double rj = r[j - 2];
    const double p0 = P[0][j], p1 = P[1][j];
    P[0][j] = P[j][0] = (p0 + cdt * p1) * rj;
    P[1][j] = P[j][1] = ae * p1 * rj;
    b->mean[j] *= rj;
    for (int i = 2; i <= j; ++i) {
      const double v = r[i - 2] * rj * P[i][j] + (i == j ? c[j - 2] * (1.0 - rj * rj) : 0.0);
      P[i][j] = P[j][i] = v;
    }
  }
  // The [x, e] block (and the mean of x, e) exactly as the two-state filter.
  RailBelief xe;
  xe.x_m = b->mean[0];
  xe.e_mps = b->mean[1];
  xe.P_m2 = P[0][0];
  xe.P01 = P[0][1];
  xe.P11 = P[1][1];
  RailPredictDecayed(&xe, speed_mps, dt_s, a, q);
  b->mean[0] = xe.x_m;
  b->mean[1] = xe.e_mps;
  P[0][0] = xe.P_m2;
  P[0][1] = P[1][0] = xe.P01;
  P[1][1] = xe.P11;
}

template <int kN>
inline UpdateResult RailUpdateErrorStateN(RailErrorStateBelief* b, const RailSensorModel& model,
                                          const RailReadingSpan& plausible, double z,
                                          double offset_m, double gate_chi2, int j, double c,
                                          double* nis) {
  static_assert(kN >= 2 && kN <= RailErrorStateBelief::kMaxStates);
  auto& P = b->P;
  const double xe = b->mean[0] - offset_m;
  const double margin =
      model.curve == RailCurve::kPolynomial ? 0.25 : std::min(0.25, 3.0 * std::sqrt(P[0][0]));
  if (!std::isfinite(z) || !model.InRange(xe, margin)) return UpdateResult::kOutOfRange;
  if (!plausible.Contains(z)) return UpdateResult::kImplausible;
  const double H0 = model.JacobianX(xe);
  const double sigma = model.Sigma(xe);
  const bool has_state = j >= 0 && 2 + j < kN;
  const int jb = has_state ? 2 + j : 0;
  // P H' (H has entries at 0 and jb), by pairs of entries (kW of them; the rows have
  // kMaxStates >= 2 kW entries, those past kN are never read below).
  using rail_detail::V2d;
  constexpr int kW = (kN + 1) / 2;
  alignas(16) std::array<double, 2 * kW> PHt;
  if (has_state) {
    const double* rb = P[static_cast<std::size_t>(jb)].data();
    for (int w = 0; w < kW; ++w)
      rail_detail::Store2(&PHt[2 * w], rail_detail::Load2(&P[0][2 * w]) * H0 +
                                           rail_detail::Load2(rb + 2 * w) * sigma);
  } else {
    for (int w = 0; w < kW; ++w)
      rail_detail::Store2(&PHt[2 * w], rail_detail::Load2(&P[0][2 * w]) * H0 + 0.0);
  }
  const double R = sigma * sigma * (has_state ? 1.0 - c : 1.0);
  const double S = H0 * PHt[0] + (has_state ? sigma * PHt[jb] : 0.0) + R;
  const double v = z - model.Predict(xe) - (has_state ? sigma * b->mean[jb] : 0.0);
  const double d2 = v * v / S;
  if (!(d2 <= gate_chi2)) return UpdateResult::kRejected;
  for (int i = 0; i < kN; ++i) b->mean[i] += PHt[i] / S * v;
  for (int i = 0; i < kN; ++i) {
    const double pi = PHt[i];
    for (int w = 0; w < kW; ++w) {
      double* row = &P[i][2 * w];
      rail_detail::Store2(row, rail_detail::Load2(row) - pi * rail_detail::Load2(&PHt[2 * w]) / S);
    }
  }
  *nis = d2;
  return UpdateResult::kAccepted;
}

}  // namespace mcb
