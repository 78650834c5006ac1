#pragma once
// The result document (DESIGN.md "Result") and its companions: per-trial CSV and the summary
// table `mcbench run` prints. Everything outside the "timing" and "engine" members is a pure
// function of the spec: byte-identical on any thread count and run.
//
// Layout: {"version": 1, "name", "seed", "trials", "sweep": {"method"} | null, "spec": {...},
//  "points": [{"index", "params": {path: value}, "trials", "metrics": {NAME: {n, mean, std,
//  stderr, ci95: [lo, hi], min, p05, p50, p95, max}}, "failures": {lost, diverged, errors},
//  "per_trial": {"trial": [...], NAME: [...]}, "timing": {...}}], "cancelled", "engine": {...},
//  "timing": {...}}. Metrics with no value in any trial are left out; NaN is written as null.
#include <string>

#include "mcb/runner/monte_carlo.h"

namespace mcb {

std::string ResultToJson(const JobResult& result);
// One row per (point, trial): point, trial, swept params, metric values, failure flags.
std::string TrialsToCsv(const JobResult& result);
// A fixed-width table: one row per point with the main metrics (mean and 95% CI) and timing.
std::string SummaryTable(const JobResult& result);

}  // namespace mcb
