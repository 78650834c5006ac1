#pragma once
// The one seam between the Monte Carlo runner and a robot: a TrialRunner runs trial k of a
// sweep point and reports every filter step to a StepSink. The runner never sees particles,
// filters or models; a robot never sees threads, sweeps or aggregation.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "mcb/stats/trial_metrics.h"

namespace mcb {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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
  double nis = kNaN;                     // sum of accepted innovations' v' S^-1 v this step
  int nis_dof = 0;                       // their total dimension
  int measurements_used = 0;
  int measurements_rejected = 0;         // gated out, out of range or invalid
  bool resampled = false;
  bool recovered = false;                // recovery (spread / injection) acted this step
  double ess = kNaN;                     // effective sample size before resampling (PF)
  std::int64_t particles = 0;            // particles this step (PF), 0 for an EKF
};

class StepSink {
 public:
  virtual ~StepSink() = default;
  virtual void OnStep(const StepRecord& r) = 0;
};

// Options every robot's trials share, fixed per job.
struct TrialContext {
  std::uint64_t seed = 0;   // job seed
  std::uint64_t trial = 0;  // trial index within the job (the same at every sweep point)
};

// Builds the per-trial metrics from the step records (see trial_metrics.h for the rules).
class TrialRunner {
 public:
  virtual ~TrialRunner() = default;
  // Runs one trial. Pure given (context, this object): same inputs, same steps, any thread.
  // `trace` (may be null) sees every step. A trial that cannot finish returns an outcome with
  // `error` set; it never throws for bad data (data was validated when this object was built).
  virtual TrialOutcome Run(const TrialContext& context, StepSink* trace) const = 0;
  // True when the source has a reference trajectory (accuracy metrics are computed).
  virtual bool has_truth() const = 0;
  // Expected work of one trial in particle-steps (steps x particles; steps for an EKF), for
  // the job limit on total work. 0 = unknown (not limited).
  virtual std::uint64_t CostPerTrial() const { return 0; }
};

}  // namespace mcb
