#pragma once
// Job specs (DESIGN.md "Job spec", version 1) -> a validated, fully built JobPlan. Parsing is
// all-or-nothing: the first bad field gives an InputError with its JSON pointer, the value and
// the rule, and nothing runs. Building a plan also loads and fits every data file the points
// need, so a plan that exists can run.
//
// Sweeps: `sweep.method` grid (cartesian product of `values` lists, first parameter slowest),
// list (`points`: an array of {path: value} objects), random and latin (`samples` points from
// {min, max, scale: linear|log}, drawn from the stream (seed, 0, kSweep); a range whose min and
// max are both integers gives integers). A parameter is a dotted path into the spec's scenario
// or filter ("filter.particles", "scenario.source.range_sigma"); a path the robot does not know
// is rejected by its name. `sweep.reference` (default 0) is the point paired differences are
// taken against. Sensitivity: `oat` varies each parameter alone around `sweep.center` (point 0
// is the center); `morris` runs `trajectories` (default 10) Morris trajectories on a grid of
// `levels` (default 4) levels per parameter range (comparison.h has the statistics).
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mcb/core/data_cache.h"
#include "mcb/core/data_root.h"
#include "mcb/core/input_error.h"
#include "mcb/runner/filter_registry.h"
#include "mcb/runner/scenario_catalog.h"
#include "mcb/runner/sweep_design.h"
#include "mcb/runner/trial.h"
#include "mcb/stats/trial_metrics.h"

namespace mcb {

struct JobLimits {
  std::int64_t max_trials = 1'000'000;         // per sweep point
  std::int64_t max_points = 10'000;            // sweep points per job
  std::int64_t max_total_trials = 10'000'000;  // points x trials
  double max_particle_steps = 1e13;            // total work: trials x CostPerTrial() summed
  int max_threads = 256;
  std::size_t max_spec_bytes = 1 << 20;
};

struct PointPlan {
  // Swept parameter values of this point: dotted path -> the value as JSON text, in sweep order.
  std::vector<std::pair<std::string, std::string>> params;
  std::string scenario_json;  // the point's resolved scenario object
  std::string filter_json;    // the point's filter object
  std::shared_ptr<const TrialRunner> runner;
};

struct JobPlan {
  std::string name;
  std::uint64_t seed = 0;
  std::int64_t trials = 1;
  int threads = 0;                 // 0: the spec does not say (the runner's default applies)
  std::vector<Metric> metrics;     // reported metrics, in enum order
  std::string sweep_method;        // "" when the job has no sweep
  SweepDesign design;              // how the points relate (reference, oat, morris)
  std::vector<PointPlan> points;   // at least one
  std::string spec_json;           // the submitted spec, normalised (sorted keys, compact)
  bool has_truth = true;
};

// The sweep design of a spec alone (no data loaded): what merging results needs to recompute
// the comparison sections. Fails when the spec's sweep is invalid.
Expected<SweepDesign> DesignOf(std::string_view spec_json);

Expected<JobPlan> PlanJob(std::string_view spec_text, const DataRoot& data,
                          const ScenarioCatalog& catalog, const JobLimits& limits = {});
// The same, reusing `cache` across calls, with the filter types of `filters` (null: the built-in
// filters only; plugins are added by the caller, plugin/plugin_library.h): a long-lived caller (the HTTP service) plans many
// jobs over the same files and fits each model once. Cache keys name their inputs completely.
Expected<JobPlan> PlanJob(std::string_view spec_text, const DataRoot& data,
                          const ScenarioCatalog& catalog, const JobLimits& limits,
                          DataCache& cache, const FilterRegistry* filters = nullptr);

}  // namespace mcb
