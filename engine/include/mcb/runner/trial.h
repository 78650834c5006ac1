#pragma once
// The one seam between the Monte Carlo runner and a robot: a TrialRunner runs trial k of a
// sweep point and reports every filter step to a StepSink. The runner never sees particles,
// filters or models; a robot never sees threads, sweeps or aggregation.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "mcb/runner/trial_map.h"
#include "mcb/stats/step_record.h"
#include "mcb/stats/trial_metrics.h"

namespace mcb {

class StepSink {
 public:
  virtual ~StepSink() = default;
  virtual void OnStep(const StepRecord& r) = 0;
  // A trial that builds a map (grid-mapping) reports it once, after its last step.
  virtual void OnMap(const TrialMap& /*map*/) {}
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
