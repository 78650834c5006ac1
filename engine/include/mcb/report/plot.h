#pragma once
// One plot of the dashboard and the offline reports: a Vega-Lite v5 spec with its data inline
// (docs/dashboard-contract.md). `marks` is the number of data marks the rendered plot shows:
// the items of the spec's layer named "primary" (the compiled Vega mark "primary_marks"), so
// a browser test can check that the plot rendered what the data holds.
#include <cstddef>
#include <string>
#include <vector>

namespace mcb::report {

struct Plot {
  std::string name;   // unique within its list, one URL path segment ("band-position_rmse-filter.particles")
  std::string title;
  std::string kind;   // band, errorbar, forest, heatmap, morris, tornado, distribution, timing,
                      // error, nees, path, paired
  std::size_t marks = 0;
  std::string spec_json;  // the Vega-Lite spec
  std::string metric;     // the result metric it shows; "" for timing, trace and compare plots
};

// {"plots": [{name, title, kind, marks, [metric,] href: href_prefix + name}]}: the listing
// without specs (metric only when the plot has one).
std::string PlotIndexJson(const std::vector<Plot>& plots, const std::string& href_prefix);
// {"plots": [{name, title, kind, marks, [metric,] spec}]}: the specs inline.
std::string PlotsWithSpecsJson(const std::vector<Plot>& plots);
// The plot called `name`, or nullptr.
const Plot* FindPlot(const std::vector<Plot>& plots, const std::string& name);

}  // namespace mcb::report
