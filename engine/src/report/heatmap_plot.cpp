// `heatmap`: a metric's mean over a grid of exactly two swept parameters, one cell per point
// (marks: one rect per point with the metric).
#include "report/metric_rows.h"
#include "report/plot_json.h"

namespace mcb::report {

void AddHeatmapPlots(const Json& result, const SweepShape& s, std::vector<Plot>* out) {
  if (s.method != "grid" || s.params.size() != 2) return;
  const std::string& px = s.params[0];
  const std::string& py = s.params[1];
  for (const std::string& metric : MetricNames(result)) {
    Json rows = MetricRows(result, metric, "");
    if (rows.size() < 2) continue;
    std::size_t k = 0;
    for (const Json& p : result["points"]) {
      if (k >= rows.size()) break;
      if (p.value("index", 0) != rows[k]["point"].get<int>()) continue;
      rows[k]["px"] = ValueLabel(p["params"][px]);
      rows[k]["py"] = ValueLabel(p["params"][py]);
      ++k;
    }
    const std::string name = "heatmap-" + metric;
    const std::string title = metric + " over " + px + " x " + py;
    Json spec = SpecSkeleton(name, "heatmap", title, "mean over the trials of each point", rows.size());
    spec["data"] = {{"values", rows}};
    const Json x = {{"field", "px"}, {"type", "ordinal"}, {"title", px}, {"sort", nullptr}};
    const Json y = {{"field", "py"}, {"type", "ordinal"}, {"title", py}, {"sort", nullptr}};
    Json cells = {{"name", "primary"},
                  {"mark", {{"type", "rect"}}},
                  {"encoding",
                   {{"x", x}, {"y", y},
                    {"color", {{"field", "mean"}, {"type", "quantitative"},
                               {"title", MetricAxisTitle(metric)}, {"scale", {{"scheme", "viridis"}}}}},
                    {"tooltip", MetricTooltip()}}}};
    Json text = {{"mark", {{"type", "text"}, {"fontSize", 10}}},
                 {"encoding", {{"x", x}, {"y", y},
                               {"text", {{"field", "mean"}, {"type", "quantitative"}, {"format", ".3g"}}},
                               {"color", {{"value", "#fff"}}}}}};
    spec["layer"] = {cells, text};
    out->push_back(MakePlot(name, "heatmap", title, rows.size(), spec, metric));
  }
}

}  // namespace mcb::report
