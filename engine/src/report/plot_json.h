#pragma once
// Shared pieces of the Vega-Lite builders (engine/src/report/*_plot.cpp): the spec skeleton,
// axis titles with units, labels of sweep points and what a result's sweep looks like.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mcb/report/plot.h"

namespace mcb::report {

using Json = nlohmann::ordered_json;

inline constexpr const char* kVegaLiteSchema = "https://vega.github.io/schema/vega-lite/v5.json";

// {"$schema", "title": {text, subtitle}, "width", "height", "usermeta": {"mcbench": {name,
// kind, marks}}, "config"}; the caller adds data, encoding and layers.
Json SpecSkeleton(const std::string& name, const std::string& kind, const std::string& title,
                  const std::string& subtitle, std::size_t marks);
// `metric`: the result metric the plot shows ("" when none); also put in usermeta.mcbench.
Plot MakePlot(const std::string& name, const std::string& kind, const std::string& title,
              std::size_t marks, const Json& spec, const std::string& metric);

// "position_rmse (m)"; a name the metric table does not know is returned as it is.
std::string MetricAxisTitle(const std::string& metric);
std::string MetricUnit(const std::string& metric);  // "" when unknown or unitless

// A parameter value as a label: strings without quotes, numbers as %g, objects as JSON.
std::string ValueLabel(const Json& v);
// "filter.particles=250, filter.resampling=systematic"; "point N" without params.
std::string PointLabel(const Json& point);
// The point's params except `skip` as a label ("" when none is left).
std::string OtherParamsLabel(const Json& point, const std::string& skip);

// What the builders need to know about a result's sweep.
struct SweepShape {
  std::string method;                // "" without a sweep
  std::vector<std::string> params;   // swept paths, in the first point's order
  std::vector<bool> numeric;         // every point's value is a number
  std::size_t reference = 0;
};
SweepShape ShapeOf(const Json& result);

// The metric names the result reports, in the order of the first point that has each.
std::vector<std::string> MetricNames(const Json& result);
// A finite number, or null.
Json Finite(const Json& v);

// One builder per plot kind (each in its own file); each appends its plots.
void AddBandPlots(const Json& result, const SweepShape& s, std::vector<Plot>* out);
void AddErrorbarPlots(const Json& result, const SweepShape& s, std::vector<Plot>* out);
void AddForestPlots(const Json& result, const SweepShape& s, std::vector<Plot>* out);
void AddHeatmapPlots(const Json& result, const SweepShape& s, std::vector<Plot>* out);
void AddMorrisPlots(const Json& result, const SweepShape& s, std::vector<Plot>* out);
void AddTornadoPlots(const Json& result, const SweepShape& s, std::vector<Plot>* out);
void AddDistributionPlots(const Json& result, const SweepShape& s, std::vector<Plot>* out);
void AddTimingPlots(const Json& result, const SweepShape& s, std::vector<Plot>* out);

}  // namespace mcb::report
