// `forest`: every point's paired difference to the reference point (point - reference over the
// trials both ran, 95% t interval; runner/comparison.h) per metric, with a rule at zero
// (marks: one point per non-reference point).
#include "report/plot_json.h"

namespace mcb::report {

void AddForestPlots(const Json& result, const SweepShape& s, std::vector<Plot>* out) {
  const Json& points = result["points"];
  if (s.method.empty() || points.size() < 2 || s.reference >= points.size()) return;
  const std::string reference = PointLabel(points[s.reference]);
  for (const std::string& metric : MetricNames(result)) {
    Json rows = Json::array();
    for (const Json& p : points) {
      if (!p.contains("paired") || !p["paired"].contains(metric)) continue;
      const Json& d = p["paired"][metric];
      const Json mean = Finite(d.value("mean", Json()));
      if (mean.is_null()) continue;
      Json lo = mean, hi = mean;
      if (d.contains("ci95") && d["ci95"].size() == 2) {
        if (!Finite(d["ci95"][0]).is_null()) lo = d["ci95"][0];
        if (!Finite(d["ci95"][1]).is_null()) hi = d["ci95"][1];
      }
      rows.push_back({{"point", p.value("index", 0)}, {"label", PointLabel(p)}, {"delta", mean},
                      {"lo", lo}, {"hi", hi}, {"n", d.value("n", 0)}});
    }
    if (rows.empty()) continue;
    const std::string name = "forest-" + metric;
    const std::string title = metric + ": paired difference to the reference point";
    Json spec = SpecSkeleton(name, "forest", title,
                             "point - reference (" + reference + "), 95% CI over common trials",
                             rows.size());
    spec["height"] = std::max<std::size_t>(120, 22 * rows.size());
    spec["data"] = {{"values", rows}};
    const std::string axis = "difference in " + MetricAxisTitle(metric);
    Json y = {{"field", "label"}, {"type", "nominal"}, {"title", "point"}, {"sort", nullptr}};
    Json zero = {{"mark", {{"type", "rule"}, {"strokeDash", {4, 4}}, {"color", "#888"}}},
                 {"encoding", {{"x", {{"datum", 0}, {"type", "quantitative"}}}}}};
    Json ci = {{"mark", {{"type", "rule"}, {"strokeWidth", 2}}},
               {"encoding", {{"y", y},
                             {"x", {{"field", "lo"}, {"type", "quantitative"}, {"title", axis}}},
                             {"x2", {{"field", "hi"}}}}}};
    Json dots = {{"name", "primary"},
                 {"mark", {{"type", "point"}, {"filled", true}, {"size", 60}}},
                 {"encoding",
                  {{"y", y},
                   {"x", {{"field", "delta"}, {"type", "quantitative"}, {"title", axis}}},
                   {"tooltip", Json::array({{{"field", "label"}, {"type", "nominal"}, {"title", "point"}},
                                            {{"field", "delta"}, {"type", "quantitative"}, {"format", ".4g"}},
                                            {{"field", "lo"}, {"type", "quantitative"}, {"format", ".4g"}},
                                            {{"field", "hi"}, {"type", "quantitative"}, {"format", ".4g"}},
                                            {{"field", "n"}, {"type", "quantitative"}, {"title", "paired trials"}}})}}}};
    spec["layer"] = {zero, ci, dots};
    out->push_back(MakePlot(name, "forest", title, rows.size(), spec, metric));
  }
}

}  // namespace mcb::report
