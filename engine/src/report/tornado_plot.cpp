// `tornado`: one-at-a-time sensitivity of one metric: each parameter value's paired delta to
// the center point with its 95% CI, largest |delta| first (marks: one bar per OAT value).
#include <algorithm>
#include <cmath>

#include "report/plot_json.h"

namespace mcb::report {

void AddTornadoPlots(const Json& result, const SweepShape& s, std::vector<Plot>* out) {
  if (s.method != "oat" || !result.contains("sensitivity")) return;
  const Json& metrics = result["sensitivity"].value("metrics", Json::object());
  for (const auto& [metric, per_param] : metrics.items()) {
    std::vector<Json> rows;
    for (const auto& [param, values] : per_param.items()) {
      for (const Json& v : values) {
        const Json delta = Finite(v.value("delta", Json()));
        if (delta.is_null()) continue;
        Json lo = delta, hi = delta;
        if (v.contains("ci95") && v["ci95"].size() == 2) {
          if (!Finite(v["ci95"][0]).is_null()) lo = v["ci95"][0];
          if (!Finite(v["ci95"][1]).is_null()) hi = v["ci95"][1];
        }
        rows.push_back({{"label", param + " = " + ValueLabel(v["value"])}, {"parameter", param},
                        {"delta", delta}, {"lo", lo}, {"hi", hi}, {"n", v.value("n", 0)}});
      }
    }
    if (rows.empty()) continue;
    std::stable_sort(rows.begin(), rows.end(), [](const Json& a, const Json& b) {
      return std::fabs(a["delta"].get<double>()) > std::fabs(b["delta"].get<double>());
    });
    const std::string name = "tornado-" + metric;
    const std::string title = "One-at-a-time sensitivity of " + metric;
    Json spec = SpecSkeleton(name, "tornado", title,
                             "paired change from the center point, 95% CI", rows.size());
    spec["height"] = std::max<std::size_t>(120, 22 * rows.size());
    spec["data"] = {{"values", rows}};
    const std::string axis = "change in " + MetricAxisTitle(metric);
    const Json y = {{"field", "label"}, {"type", "nominal"}, {"title", "parameter value"}, {"sort", nullptr}};
    Json bars = {{"name", "primary"},
                 {"mark", {{"type", "bar"}}},
                 {"encoding", {{"y", y},
                               {"x", {{"field", "delta"}, {"type", "quantitative"}, {"title", axis}}},
                               {"color", {{"field", "parameter"}, {"type", "nominal"}}},
                               {"tooltip", Json::array({{{"field", "label"}},
                                                        {{"field", "delta"}, {"format", ".4g"}},
                                                        {{"field", "lo"}, {"format", ".4g"}},
                                                        {{"field", "hi"}, {"format", ".4g"}},
                                                        {{"field", "n"}}})}}}};
    Json ci = {{"mark", {{"type", "rule"}}},
               {"encoding", {{"y", y}, {"x", {{"field", "lo"}, {"type", "quantitative"}, {"title", axis}}},
                             {"x2", {{"field", "hi"}}}}}};
    spec["layer"] = {bars, ci};
    out->push_back(MakePlot(name, "tornado", title, rows.size(), spec, metric));
  }
}

}  // namespace mcb::report
