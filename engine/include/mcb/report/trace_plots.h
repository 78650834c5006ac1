#pragma once
// The plots of one trial's trace (the CSV `mcbench trace` writes; runner/trace.h), and the
// trace as JSON for the HTTP API:
//  - `error`: the position error over time with the filter's own +-2 sigma band (rail: the
//    signed error est_x_m - truth_x_m against +-2 sigma_x_m; planar: |p_est - p_true| against
//    the 2-sigma radius 2 sqrt(sigma_x^2 + sigma_y^2)); marks: one line item per step with both;
//  - `nees`: NEES over time with the two-sided 95% chi-square band for the step's dof; marks:
//    one line item per step with a NEES;
//  - `path` (planar): the reference, the estimate and the odometry alone (the trace's odom_*
//    columns, dashed; clipped to the extent of the others) over the lab map image, with the
//    beacons; marks: one line item per step with an estimate. The other series are the layers
//    `reference`, `odometry`, `beacons`, their item counts in usermeta.mcbench.series;
//  (`error` and `nees` are left out when they would have no marks: a trial without a covariance.)
//  - `map` (a grid-mapping trial, when the context has its built map): the built map as a heat
//    map of occupancy probability (0 white, 1 black, scheme "greys") in the grid's own frame
//    (the lab map.yaml's), cells pooled into square blocks of k x k (k = ceil(max(width,
//    height) / 160)) showing the largest probability of their observed cells (p not 0.5; so that
//    walls one cell thick survive the pooling); only blocks with an observed cell are drawn;
//    marks: one rect per drawn block.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mcb/core/input_error.h"
#include "mcb/report/plot.h"
#include "mcb/runner/trial_map.h"

namespace mcb::report {

// The map image under the path: its URL (an http path or a data: URL) and where it lies in
// the map frame (metres; from the map's YAML origin and resolution).
struct MapImage {
  std::string url;
  double x_min_m = 0, y_min_m = 0, x_max_m = 0, y_max_m = 0;
};
struct BeaconMark {
  int id = 0;
  double x_m = 0, y_m = 0;
};
struct TraceContext {
  std::string robot;  // "rail" or "planar"
  std::string title;  // e.g. "job 3f2a, point 1, trial 4"
  std::optional<MapImage> map;
  std::vector<BeaconMark> beacons;
  std::optional<TrialMap> built_map;  // the map a grid-mapping trial built (runner/trial_map.h)
};

Expected<std::vector<Plot>> TracePlots(std::string_view trace_csv, const TraceContext& context);

// {"columns": [names...], "rows": [[values...]...]}: the CSV's cells as numbers, empty -> null.
Expected<std::string> TraceCsvToJson(std::string_view trace_csv);

}  // namespace mcb::report
