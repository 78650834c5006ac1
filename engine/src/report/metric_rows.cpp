#include "report/metric_rows.h"

namespace mcb::report {

bool SweepsAlongParameters(const SweepShape& s) {
  return !s.params.empty() &&
         (s.method == "grid" || s.method == "list" || s.method == "random" || s.method == "latin");
}

Json MetricRows(const Json& result, const std::string& metric, const std::string& param) {
  Json rows = Json::array();
  for (const Json& p : result["points"]) {
    if (!p.contains("metrics") || !p["metrics"].contains(metric)) continue;
    const Json& m = p["metrics"][metric];
    const Json mean = Finite(m.value("mean", Json()));
    if (mean.is_null()) continue;
    Json lo = mean, hi = mean;
    if (m.contains("ci95") && m["ci95"].is_array() && m["ci95"].size() == 2) {
      if (!Finite(m["ci95"][0]).is_null()) lo = m["ci95"][0];
      if (!Finite(m["ci95"][1]).is_null()) hi = m["ci95"][1];
    }
    Json row = {{"point", p.value("index", 0)}, {"label", PointLabel(p)}};
    if (!param.empty()) {
      const Json& v = p["params"].contains(param) ? p["params"][param] : Json();
      row["x"] = v.is_number() ? v : Json(ValueLabel(v));
      row["series"] = OtherParamsLabel(p, param);
    }
    row["mean"] = mean;
    row["lo"] = lo;
    row["hi"] = hi;
    row["n"] = m.value("n", 0);
    rows.push_back(std::move(row));
  }
  return rows;
}

Json MetricTooltip() {
  Json t = Json::array({{{"field", "label"}, {"type", "nominal"}, {"title", "point"}},
                        {{"field", "mean"}, {"type", "quantitative"}, {"format", ".4g"}},
                        {{"field", "lo"}, {"type", "quantitative"}, {"title", "ci95 lo"}, {"format", ".4g"}},
                        {{"field", "hi"}, {"type", "quantitative"}, {"title", "ci95 hi"}, {"format", ".4g"}},
                        {{"field", "n"}, {"type", "quantitative"}, {"title", "trials"}}});
  return t;
}

}  // namespace mcb::report
