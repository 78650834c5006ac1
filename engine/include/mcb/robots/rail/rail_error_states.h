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
#include <array>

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
// Both for a size known at compile time (the same bits): robots/rail/rail_error_states_n.h.


}  // namespace mcb
