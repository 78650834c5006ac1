#pragma once
// The Monte Carlo runner: every (point, trial) of a JobPlan, in parallel on oneTBB, each trial
// with its own keyed streams, results stored in the trial's own slot and aggregated in trial
// order, so results do not depend on thread count or scheduling (DESIGN.md "Determinism").
// A finished trial keeps only its metric values, never its trajectory.
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "mcb/runner/job_spec.h"
#include "mcb/stats/consistency.h"
#include "mcb/stats/summary.h"
#include "mcb/stats/trial_metrics.h"

namespace mcb {

struct RunOptions {
  int threads = 0;  // 0: the spec's `threads`, else every hardware thread
  // Trials of this shard: those with index % shard_count == shard_index.
  std::uint64_t shard_index = 0;
  std::uint64_t shard_count = 1;
  std::atomic<std::uint64_t>* trials_done = nullptr;  // progress, incremented per finished trial
  const std::atomic<bool>* cancel = nullptr;           // stops starting new trials when set
  // Trials already done (e.g. restored from a store after a restart), keyed by
  // (point index, trial index): reused as they are instead of being run again.
  const std::map<std::pair<std::size_t, std::uint64_t>, TrialOutcome>* completed = nullptr;
  // Called for every trial this run finishes, from worker threads, possibly concurrently.
  std::function<void(std::size_t point, std::uint64_t trial, const TrialOutcome&)> on_trial;
};

struct PointTiming {
  double wall_s = 0.0;          // wall clock of the whole point
  Summary trial_wall_s;         // per-trial wall time
  double step_ns_p50 = 0.0;     // per-step time: each trial's wall time / its steps, p50 and
  double step_ns_p99 = 0.0;     //   p99 over trials
  double particle_steps_per_s = 0.0;  // particle-steps per second of trial (per thread)
  double trials_per_s = 0.0;          // trials finished per wall-clock second
};

struct PointResult {
  std::vector<std::pair<std::string, std::string>> params;  // dotted path -> JSON value text
  std::vector<std::uint64_t> trial_indices;                 // ascending
  std::vector<TrialOutcome> outcomes;                       // parallel to trial_indices
  // The outcomes' per-step NEES summed per step (RunJob), or read from a result (shards keep
  // it, not the per-trial series, and MergeShards adds it).
  StepNeesSums step_nees;
  PointTiming timing;
};

struct EngineInfo {
  std::string version, git_revision, build_type, compiler, cpu;
  int threads = 0;
  // The particle filter's kernel variant in this process: "avx512", "avx2" or "baseline"
  // (core/simd_dispatch.h): results are the same with either, timings are not.
  std::string simd;
};

struct JobResult {
  std::string name;
  std::uint64_t seed = 0;
  std::int64_t trials = 0;        // trials per point in the whole job
  std::vector<Metric> metrics;
  std::string sweep_method;
  SweepDesign design;
  std::string spec_json;
  std::uint64_t shard_index = 0, shard_count = 1;
  std::vector<PointResult> points;
  EngineInfo engine;
  bool cancelled = false;
  double wall_s = 0.0;
  std::int64_t peak_rss_bytes = 0;
};

EngineInfo CurrentEngineInfo(int threads);

JobResult RunJob(const JobPlan& plan, const RunOptions& options);

}  // namespace mcb
