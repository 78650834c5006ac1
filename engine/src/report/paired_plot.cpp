// `paired`: baseline against current per metric and point, as the gate judged them.
#include <algorithm>
#include <cmath>

#include "mcb/report/compare_plots.h"
#include "report/plot_json.h"

namespace mcb::report {

std::vector<Plot> ComparePlots(const gate::GateReport& report) {
  Json rows = Json::array();
  for (const gate::GateRow& r : report.rows) {
    if (r.timing || !std::isfinite(r.baseline) || !std::isfinite(r.current)) continue;
    const double scale = std::fabs(r.baseline) > 0 ? 100.0 / std::fabs(r.baseline) : NAN;
    if (!std::isfinite(scale)) continue;
    const double change = (r.current - r.baseline) * scale;
    double lo = change, hi = change;
    if (std::isfinite(r.ci95_lo) && std::isfinite(r.ci95_hi) &&
        r.direction != gate::Direction::kCloserToOneIsBetter) {
      lo = r.ci95_lo * scale;
      hi = r.ci95_hi * scale;
    }
    rows.push_back({{"label", r.metric + " @ " + r.point}, {"metric", r.metric}, {"point", r.point},
                    {"baseline", r.baseline}, {"current", r.current}, {"change_pct", change},
                    {"lo", lo}, {"hi", hi}, {"verdict", gate::VerdictName(r.verdict)},
                    {"unit", MetricUnit(r.metric)}});
  }
  const std::string title = "Current against baseline, per metric and point";
  Json spec = SpecSkeleton("paired", "paired", title,
                           "relative change of the mean (current / baseline - 1) with the 95% CI of the change",
                           rows.size());
  spec["height"] = std::max<std::size_t>(120, 20 * rows.size());
  spec["data"] = {{"values", rows}};
  const Json y = {{"field", "label"}, {"type", "nominal"}, {"title", "metric @ point"}, {"sort", nullptr}};
  const std::string axis = "change from baseline (%)";
  Json zero = {{"mark", {{"type", "rule"}, {"strokeDash", {4, 4}}, {"color", "#888"}}},
               {"encoding", {{"x", {{"datum", 0}, {"type", "quantitative"}}}}}};
  Json ci = {{"mark", {{"type", "rule"}, {"strokeWidth", 2}}},
             {"encoding", {{"y", y}, {"x", {{"field", "lo"}, {"type", "quantitative"}, {"title", axis}}},
                           {"x2", {{"field", "hi"}}}}}};
  Json dots = {{"name", "primary"},
               {"mark", {{"type", "point"}, {"filled", true}, {"size", 60}}},
               {"encoding",
                {{"y", y},
                 {"x", {{"field", "change_pct"}, {"type", "quantitative"}, {"title", axis}}},
                 {"color", {{"field", "verdict"}, {"type", "nominal"},
                            {"scale", {{"domain", {"pass", "improved", "inconclusive", "regressed"}},
                                       {"range", {"#4c78a8", "#54a24b", "#f58518", "#e45756"}}}}}},
                 {"tooltip", Json::array({{{"field", "metric"}}, {{"field", "point"}},
                                          {{"field", "baseline"}, {"format", ".4g"}},
                                          {{"field", "current"}, {"format", ".4g"}},
                                          {{"field", "unit"}},
                                          {{"field", "change_pct"}, {"format", ".3g"}, {"title", "change (%)"}},
                                          {{"field", "verdict"}}})}}}};
  spec["layer"] = {zero, ci, dots};
  return {MakePlot("paired", "paired", title, rows.size(), spec, "")};
}

}  // namespace mcb::report
