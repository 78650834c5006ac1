// `distribution`: a metric's per-trial values of every point as a strip of ticks (marks: one
// tick per finite value; at most kMaxDistributionValues, the first trials of each point).
#include <algorithm>

#include "mcb/report/result_plots.h"
#include "report/plot_json.h"

namespace mcb::report {

void AddDistributionPlots(const Json& result, const SweepShape& s, std::vector<Plot>* out) {
  (void)s;
  const Json& points = result["points"];
  if (points.empty()) return;
  const std::size_t per_point = std::max<std::size_t>(1, kMaxDistributionValues / points.size());
  for (const std::string& metric : MetricNames(result)) {
    Json rows = Json::array();
    bool cut = false;
    for (const Json& p : points) {
      if (!p.contains("per_trial") || !p["per_trial"].contains(metric)) continue;
      const Json& values = p["per_trial"][metric];
      const Json& trials = p["per_trial"]["trial"];
      const std::string label = PointLabel(p);
      std::size_t taken = 0;
      for (std::size_t k = 0; k < values.size(); ++k) {
        if (Finite(values[k]).is_null()) continue;
        if (taken == per_point) {
          cut = true;
          break;
        }
        rows.push_back({{"label", label}, {"trial", k < trials.size() ? trials[k] : Json(k)},
                        {"value", values[k]}});
        ++taken;
      }
    }
    if (rows.empty()) continue;
    const std::string name = "distribution-" + metric;
    const std::string title = metric + " per trial";
    const std::string subtitle = cut ? "the first " + std::to_string(per_point) + " trials of each point"
                                     : "every trial of every point";
    Json spec = SpecSkeleton(name, "distribution", title, subtitle, rows.size());
    spec["data"] = {{"values", rows}};
    spec["name"] = "primary";
    spec["mark"] = {{"type", "tick"}, {"opacity", 0.5}};
    spec["encoding"] = {
        {"x", {{"field", "label"}, {"type", "nominal"}, {"title", "point"}, {"sort", nullptr}}},
        {"y", {{"field", "value"}, {"type", "quantitative"}, {"title", MetricAxisTitle(metric)},
               {"scale", {{"zero", false}}}}},
        {"tooltip", Json::array({{{"field", "label"}, {"title", "point"}}, {{"field", "trial"}},
                                 {{"field", "value"}, {"format", ".4g"}}})}};
    out->push_back(MakePlot(name, "distribution", title, rows.size(), spec, metric));
  }
}

}  // namespace mcb::report
