// `band`: a metric's mean against one numeric swept parameter with its 95% CI band, one series
// per combination of the other swept parameters (marks: one point per sweep point).
#include <algorithm>
#include <set>

#include "report/metric_rows.h"
#include "report/plot_json.h"

namespace mcb::report {

void AddBandPlots(const Json& result, const SweepShape& s, std::vector<Plot>* out) {
  if (!SweepsAlongParameters(s)) return;
  for (std::size_t i = 0; i < s.params.size(); ++i) {
    if (!s.numeric[i]) continue;
    const std::string& param = s.params[i];
    for (const std::string& metric : MetricNames(result)) {
      const Json rows = MetricRows(result, metric, param);
      std::set<double> xs;
      bool positive = true;
      for (const Json& r : rows) {
        xs.insert(r["x"].get<double>());
        positive = positive && r["x"].get<double>() > 0;
      }
      if (xs.size() < 2) continue;
      const bool log_x = positive && *xs.rbegin() / *xs.begin() >= 10.0;
      const bool series = s.params.size() > 1;
      const std::string name = "band-" + metric + "-" + param;
      const std::string title = metric + " vs " + param;
      Json spec = SpecSkeleton(name, "band", title, "mean and 95% CI over the trials of each point",
                               rows.size());
      spec["data"] = {{"values", rows}};
      Json x = {{"field", "x"}, {"type", "quantitative"}, {"title", param},
                {"scale", {{"type", log_x ? "log" : "linear"}, {"zero", false}}}};
      Json y = {{"field", "mean"}, {"type", "quantitative"}, {"title", MetricAxisTitle(metric)},
                {"scale", {{"zero", false}}}};
      Json color = {{"field", "series"}, {"type", "nominal"}, {"title", "other parameters"}};
      Json band = {{"mark", {{"type", "area"}, {"opacity", 0.2}}},
                   {"encoding", {{"x", x}, {"y", {{"field", "lo"}, {"type", "quantitative"},
                                                  {"title", MetricAxisTitle(metric)}}},
                                 {"y2", {{"field", "hi"}}}}}};
      Json line = {{"mark", {{"type", "line"}}}, {"encoding", {{"x", x}, {"y", y}}}};
      Json points = {{"name", "primary"},
                     {"mark", {{"type", "point"}, {"filled", true}, {"size", 50}}},
                     {"encoding", {{"x", x}, {"y", y}, {"tooltip", MetricTooltip()}}}};
      if (series)
        for (Json* layer : {&band, &line, &points}) (*layer)["encoding"]["color"] = color;
      spec["layer"] = {band, line, points};
      out->push_back(MakePlot(name, "band", title, rows.size(), spec, metric));
    }
  }
}

}  // namespace mcb::report
