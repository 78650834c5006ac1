#pragma once
// What one filter step reports (StepRecord): the input of the per-trial metrics
// (trial_metrics.h) and of traces. Robots fill it in (runner/trial.h: TrialRunner, StepSink).
#include <array>
#include <cstdint>
#include <limits>

#include "mcb/core/nan.h"

namespace mcb {

// What one filter step reports, for metrics and traces. Units: m, m/s, rad.
// Rail: state [x_m, v_mps, -]; planar: [x_m, y_m, heading_rad] in the map frame.
struct StepRecord {
  std::uint64_t step = 0;
  double time_s = 0.0;
  bool has_truth = false;                // false: no reference here; left out of error metrics
  std::array<double, 3> truth{kNaN, kNaN, kNaN};
  std::array<double, 3> estimate{kNaN, kNaN, kNaN};
  std::array<double, 3> sigma{kNaN, kNaN, kNaN};  // sqrt(diag P) or the particles' spread
  double position_error_m = kNaN;        // |p_est - p_true|
  double heading_error_rad = kNaN;       // wrapped into [-pi, pi); planar only
  double nees = kNaN;                    // e' P^-1 e over the `nees_dof` compared components
  int nees_dof = 0;
  // NEES of the same error against the filter's covariance plus the reference's own (recorded
  // runs whose reference has a known error, e.g. the SLAM pose); NaN elsewhere. Same dof.
  double nees_reference = kNaN;
  double nis = kNaN;                     // sum of accepted innovations' v' S^-1 v this step
  int nis_dof = 0;                       // their total dimension
  int measurements_used = 0;
  int measurements_rejected = 0;         // gated out, out of range or invalid
  bool resampled = false;
  bool recovered = false;                // recovery (spread / injection) acted this step
  double ess = kNaN;                     // effective sample size before resampling (PF)
  std::int64_t particles = 0;            // particles this step (PF), 0 for an EKF
  // The posterior Cramer-Rao bound at this step (stats/pcrlb.h; simulated worlds only, NaN
  // elsewhere and after a kidnap): sqrt of the trace of the bound's position block (the RMS
  // position error no estimator can beat) and sqrt of its heading variance (planar).
  double bound_position_sigma_m = kNaN;
  double bound_heading_sigma_rad = kNaN;

  // Odometry alone, for traces: dead reckoning started at the run's first reference pose.
  // Planar: the odometry pose in the map frame [x_m, y_m, heading_rad]. Rail (no odometry
  // sensor): the motion model's speed of the commands integrated, [x_m, v_mps, -].
  std::array<double, 3> odometry{kNaN, kNaN, kNaN};
};

}  // namespace mcb
