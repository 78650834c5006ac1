#pragma once
// The result document (DESIGN.md "Result") and its companions: per-trial CSV and the summary
// table `mcbench run` prints. Everything outside the "timing" and "engine" members is a pure
// function of the spec: byte-identical on any thread count and run.
//
// Layout: {"version": 1, "name", "seed", "trials", "sweep": {"method"} | null, "spec": {...},
//  "points": [{"index", "params": {path: value}, "trials", "metrics": {NAME: {n, mean, std,
//  stderr, ci95: [lo, hi], min, p05, p50, p95, max}}, "failures": {lost, diverged, errors},
//  "per_trial": {"trial": [...], "diverged": [0|1], "error": [null|message], NAME: [...]}
//  (the per-trial "lost" metric is the lost flag), "timing": {...}}], "cancelled", "engine": {...},
//  "timing": {...}}. Metrics with no value in any trial are left out; NaN is written as null.
#include <string>
#include <string_view>
#include <vector>

#include "mcb/core/input_error.h"
#include "mcb/runner/monte_carlo.h"

namespace mcb {

std::string ResultToJson(const JobResult& result);
// Reads a result document back: params, per-trial values and flags (what merging and the gate
// need). Timing and engine metadata are read but not exact. Errors name the file and field.
Expected<JobResult> ResultFromJson(std::string_view text, const std::string& display_name);

// Merges the shards of one job (`mcbench run --shard K/N`): same spec, same shard count, every
// shard index exactly once. The merged result equals the unsplit run's (timing aside).
Expected<JobResult> MergeShards(std::vector<JobResult> shards);

// One trial's outcome as compact JSON and back, exactly (doubles round-trip). Metrics are
// stored by name, NaN ones left out: {"metrics": {"position_rmse": 0.12, ...}, "lost", ...}.
// Reading gives NaN for a metric the text lacks (stored before the metric existed) and skips
// names this build does not know, so adding or retiring a metric keeps stored trials usable.
std::string TrialOutcomeToJson(const TrialOutcome& o);
Expected<TrialOutcome> TrialOutcomeFromJson(std::string_view text);

// One row per (point, trial): point, trial, swept params, metric values, failure flags.
std::string TrialsToCsv(const JobResult& result);
// A fixed-width table: one row per point with the main metrics (mean and 95% CI) and timing.
std::string SummaryTable(const JobResult& result);

}  // namespace mcb
