#pragma once
// The posterior Cramer-Rao bound (stats/pcrlb.h) of the simulated rail world (rail_trial.h),
// along one trial's true trajectory. State [x_m, e_mps] (position and the Gauss-Markov speed
// error), the world's own linear motion
//   x_{k+1} = x_k + dt (s_k + c_k e_k) + w_k, Var w = (q_white + q_white_per_m |s_k|) dt;
//   e_{k+1} = a e_k + v_k, a = exp(-dt / tau), Var v = sigma^2 (1 - a^2)
// with c_k = DriftScale (rail_models.h: s_k for speed-proportional drift, else 1)
// (the clamp at the rail's ends is left out), from the initial belief every rail estimator is
// given (Var x_0 = initial_sigma_m^2, the trial setup's) and the world's Var e_0 = sigma^2.
// Measurements: all six sensors of the world, every step (the world synthesises them whatever
// an estimator reads, so an estimator that reads fewer leaves information unused), each with
// H = h'(x(t - delay)) [1, -delay c_k] at the true delayed position (x(t - delay) ~ x_t - delay
// (s + c e): the process noise over the delay is left out, which makes a reading look more
// informative, so the bound stays a bound) and information (1 - outlier_rate) / sigma(x)^2: an
// outlier reading is drawn independently of x and carries none, and Fisher information is convex
// in the density, so the mixture carries at most that. The bound is the Kalman filter's
// covariance of this linearised model evaluated at the truth; expectations over the trajectory
// are taken at the trial's own one.
#include <array>
#include <vector>

#include "mcb/robots/rail/rail_models.h"
#include "mcb/stats/pcrlb.h"

namespace mcb {

// One entry per step of `time_s` (position sigma only; heading NaN). `truth_m` has the same
// size (the simulated truth); `speed_mps` the world's modelled speeds s_k (ModelledSpeeds),
// needed with speed-proportional drift (missing entries count as 0 there). Where a given
// s_{k-1} is 0 the world is at rest (rail_trial.h, hold_at_rest): step k adds neither noise nor
// information. `decay`, if given, holds exp(-(t_{k+1} - t_k) / max(tau, 1e-6)) per interval k
// (as RailTrialRunner precomputes it for the world; the same numbers, computed once per profile);
// `delayed_truth`, if given, per sensor the truth at t_k - delay (n entries each; the runner's,
// which its readings use too), else interpolated here.
std::vector<StepBound> RailSimulatorBound(const std::vector<double>& time_s,
                                          const std::vector<double>& truth_m, const RailModels& models,
                                          double initial_sigma_m,
                                          const std::vector<double>& speed_mps = {},
                                          const std::vector<double>* decay = nullptr,
                                          const std::array<const double*, kRailSensorCount>*
                                              delayed_truth = nullptr);

// The same bound of a world with correlated_errors (rail_trial.h): the state grows by each
// sensor's shared error b_j (c_j > 0), a Gauss-Markov process in the sensor's true travelled
// distance |x_d,k - x_d,k-1| (rail_error_states.h), and a reading's H gains sigma(x_d) at b_j
// with the white part's information (1 - outlier_rate) / ((1 - c_j) sigma^2). `decay` and
// `delayed_truth` are required here (the runner's).
std::vector<StepBound> RailCorrelatedWorldBound(
    const std::vector<double>& time_s, const std::vector<double>& truth_m,
    const RailModels& models, double initial_sigma_m, const std::vector<double>& speed_mps,
    const std::vector<double>& decay,
    const std::array<const double*, kRailSensorCount>& delayed_truth);

}  // namespace mcb
