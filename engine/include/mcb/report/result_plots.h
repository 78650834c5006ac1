#pragma once
// Every plot of one result document (runner/result_json.h), as the job view and `mcbench
// report` show them. Which plots a result gets (docs/dashboard-contract.md has the marks):
//  - each metric against each swept parameter (grid, list, random, latin): `band` for a
//    numeric parameter (mean line, 95% CI band, log x when the values span a decade or more),
//    `errorbar` for a categorical one; one series per value of the other swept parameters;
//  - `forest`: each point's paired difference to the reference point (a sweep of 2+ points);
//  - `heatmap`: the metric's mean over a 2-parameter grid;
//  - `morris`: mu* against sigma per parameter; `tornado`: OAT deltas (sensitivity sweeps);
//  - `distribution`: the per-trial values of every point (at most kMaxDistributionValues in
//    all, the first trials of each point; the subtitle says so when cut);
//  - `timing`: trials/s per point, and particle-steps/s when the filter has particles.
// Axis titles carry the metric's unit from the metric table (stats/metric_table.h).
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "mcb/core/input_error.h"
#include "mcb/report/plot.h"

namespace mcb::report {

inline constexpr std::size_t kMaxDistributionValues = 20000;

// Fails (naming `display_name`) when the text is not a result document.
Expected<std::vector<Plot>> ResultPlots(std::string_view result_json, const std::string& display_name);

}  // namespace mcb::report
