// `morris`: Morris mu* against sigma per parameter for one metric (runner/comparison.h), with
// the 95% bootstrap interval of mu* as a rule (marks: one point per parameter).
#include "report/plot_json.h"

namespace mcb::report {

void AddMorrisPlots(const Json& result, const SweepShape& s, std::vector<Plot>* out) {
  if (s.method != "morris" || !result.contains("sensitivity")) return;
  const Json& metrics = result["sensitivity"].value("metrics", Json::object());
  for (const auto& [metric, per_param] : metrics.items()) {
    Json rows = Json::array();
    for (const auto& [param, e] : per_param.items()) {
      const Json mu_star = Finite(e.value("mu_star", Json()));
      const Json sigma = Finite(e.value("sigma", Json()));
      if (mu_star.is_null() || sigma.is_null()) continue;
      Json lo = mu_star, hi = mu_star;
      if (e.contains("mu_star_ci95") && e["mu_star_ci95"].size() == 2) {
        if (!Finite(e["mu_star_ci95"][0]).is_null()) lo = e["mu_star_ci95"][0];
        if (!Finite(e["mu_star_ci95"][1]).is_null()) hi = e["mu_star_ci95"][1];
      }
      rows.push_back({{"parameter", param}, {"mu_star", mu_star}, {"sigma", sigma},
                      {"mu", Finite(e.value("mu", Json()))}, {"lo", lo}, {"hi", hi},
                      {"r", e.value("r", 0)}});
    }
    if (rows.empty()) continue;
    const std::string unit = MetricUnit(metric);
    const std::string per = unit.empty() ? "" : " (" + unit + " per unit range)";
    const std::string name = "morris-" + metric;
    const std::string title = "Morris screening of " + metric;
    Json spec = SpecSkeleton(name, "morris", title,
                             "mu* (mean |elementary effect|) with its 95% bootstrap CI against sigma",
                             rows.size());
    spec["data"] = {{"values", rows}};
    const Json x = {{"field", "mu_star"}, {"type", "quantitative"}, {"title", "mu*" + per}};
    const Json y = {{"field", "sigma"}, {"type", "quantitative"}, {"title", "sigma" + per}};
    Json ci = {{"mark", {{"type", "rule"}}},
               {"encoding", {{"y", y}, {"x", {{"field", "lo"}, {"type", "quantitative"}, {"title", "mu*" + per}}},
                             {"x2", {{"field", "hi"}}}}}};
    Json dots = {{"name", "primary"},
                 {"mark", {{"type", "point"}, {"filled", true}, {"size", 70}}},
                 {"encoding", {{"x", x}, {"y", y},
                               {"color", {{"field", "parameter"}, {"type", "nominal"}}},
                               {"tooltip", Json::array({{{"field", "parameter"}},
                                                        {{"field", "mu_star"}, {"format", ".4g"}},
                                                        {{"field", "sigma"}, {"format", ".4g"}},
                                                        {{"field", "mu"}, {"format", ".4g"}},
                                                        {{"field", "r"}}})}}}};
    Json labels = {{"mark", {{"type", "text"}, {"dx", 8}, {"align", "left"}}},
                   {"encoding", {{"x", x}, {"y", y}, {"text", {{"field", "parameter"}}}}}};
    spec["layer"] = {ci, dots, labels};
    out->push_back(MakePlot(name, "morris", title, rows.size(), spec, metric));
  }
}

}  // namespace mcb::report
