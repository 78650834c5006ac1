#pragma once
// The rows the sweep plots (band, errorbar, heatmap) draw: one per point with the metric.
#include <string>

#include "report/plot_json.h"

namespace mcb::report {

// True for sweeps whose points vary the parameters independently (grid, list, random, latin);
// oat and morris points are read through their sensitivity plots instead.
bool SweepsAlongParameters(const SweepShape& s);

// [{"point", "label", "x": the point's value of `param` ("" param: none), "series": the other
// params as a label, "mean", "lo", "hi", "n"}] for every point with a finite mean of `metric`;
// a CI that is null (one trial) is the mean.
Json MetricRows(const Json& result, const std::string& metric, const std::string& param);
// Tooltip fields of those rows.
Json MetricTooltip();

}  // namespace mcb::report
