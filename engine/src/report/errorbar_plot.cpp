// `errorbar`: a metric's mean against a categorical swept parameter, each point with its 95% CI
// as a rule, one series per combination of the other parameters, side by side (marks: one
// point per sweep point).
#include "report/metric_rows.h"
#include "report/plot_json.h"

namespace mcb::report {

void AddErrorbarPlots(const Json& result, const SweepShape& s, std::vector<Plot>* out) {
  if (!SweepsAlongParameters(s)) return;
  for (std::size_t i = 0; i < s.params.size(); ++i) {
    if (s.numeric[i]) continue;
    const std::string& param = s.params[i];
    for (const std::string& metric : MetricNames(result)) {
      Json rows = MetricRows(result, metric, param);
      if (rows.size() < 2) continue;
      for (Json& r : rows) r["x"] = r["x"].is_string() ? r["x"] : Json(ValueLabel(r["x"]));
      const bool series = s.params.size() > 1;
      const std::string name = "errorbar-" + metric + "-" + param;
      const std::string title = metric + " by " + param;
      Json spec = SpecSkeleton(name, "errorbar", title, "mean and 95% CI over the trials of each point",
                               rows.size());
      spec["data"] = {{"values", rows}};
      Json x = {{"field", "x"}, {"type", "nominal"}, {"title", param}, {"sort", nullptr}};
      Json y = {{"field", "mean"}, {"type", "quantitative"}, {"title", MetricAxisTitle(metric)},
                {"scale", {{"zero", false}}}};
      Json rule = {{"mark", {{"type", "rule"}, {"strokeWidth", 2}}},
                   {"encoding", {{"x", x}, {"y", {{"field", "lo"}, {"type", "quantitative"},
                                                  {"title", MetricAxisTitle(metric)}}},
                                 {"y2", {{"field", "hi"}}}}}};
      Json points = {{"name", "primary"},
                     {"mark", {{"type", "point"}, {"filled", true}, {"size", 60}}},
                     {"encoding", {{"x", x}, {"y", y}, {"tooltip", MetricTooltip()}}}};
      if (series) {
        const Json color = {{"field", "series"}, {"type", "nominal"}, {"title", "other parameters"}};
        const Json offset = {{"field", "series"}, {"type", "nominal"}};
        for (Json* layer : {&rule, &points}) {
          (*layer)["encoding"]["color"] = color;
          (*layer)["encoding"]["xOffset"] = offset;
        }
      }
      spec["layer"] = {rule, points};
      out->push_back(MakePlot(name, "errorbar", title, rows.size(), spec, metric));
    }
  }
}

}  // namespace mcb::report
