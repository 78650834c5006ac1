#include "report/plot_json.h"

#include <cmath>

#include "mcb/core/input_error.h"
#include "mcb/stats/metric_table.h"

namespace mcb::report {

Json SpecSkeleton(const std::string& name, const std::string& kind, const std::string& title,
                  const std::string& subtitle, std::size_t marks) {
  Json spec = {{"$schema", kVegaLiteSchema}};
  Json t = {{"text", title}};
  if (!subtitle.empty()) t["subtitle"] = subtitle;
  spec["title"] = std::move(t);
  spec["width"] = 520;
  spec["height"] = 300;
  spec["usermeta"] = {{"mcbench", {{"name", name}, {"kind", kind}, {"marks", marks}}}};
  spec["config"] = {{"view", {{"stroke", nullptr}}}, {"axis", {{"labelLimit", 320}}}};
  return spec;
}

Plot MakePlot(const std::string& name, const std::string& kind, const std::string& title,
              std::size_t marks, const Json& spec, const std::string& metric) {
  if (metric.empty()) return Plot{name, title, kind, marks, spec.dump(), metric};
  Json tagged = spec;
  tagged["usermeta"]["mcbench"]["metric"] = metric;
  return Plot{name, title, kind, marks, tagged.dump(), metric};
}

std::string MetricUnit(const std::string& metric) {
  const MetricInfo* info = FindMetricInfo(metric);
  return info == nullptr ? std::string() : std::string(info->unit);
}

std::string MetricAxisTitle(const std::string& metric) {
  const std::string unit = MetricUnit(metric);
  return unit.empty() ? metric : metric + " (" + unit + ")";
}

std::string ValueLabel(const Json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) return Num(v.get<double>());
  return v.dump();
}

std::string PointLabel(const Json& point) {
  std::string out;
  if (point.contains("params") && point["params"].is_object())
    for (const auto& [k, v] : point["params"].items())
      out += (out.empty() ? "" : ", ") + k + "=" + ValueLabel(v);
  return out.empty() ? "point " + std::to_string(point.value("index", 0)) : out;
}

std::string OtherParamsLabel(const Json& point, const std::string& skip) {
  std::string out;
  if (point.contains("params") && point["params"].is_object())
    for (const auto& [k, v] : point["params"].items())
      if (k != skip) out += (out.empty() ? "" : ", ") + k + "=" + ValueLabel(v);
  return out;
}

SweepShape ShapeOf(const Json& result) {
  SweepShape s;
  if (result.contains("sweep") && result["sweep"].is_object()) {
    s.method = result["sweep"].value("method", "");
    s.reference = result["sweep"].value("reference", std::size_t{0});
  }
  const Json& points = result["points"];
  if (points.empty() || !points[0].contains("params")) return s;
  for (const auto& [k, v] : points[0]["params"].items()) {
    s.params.push_back(k);
    bool numeric = true;
    for (const Json& p : points) {
      const Json* value = p["params"].contains(k) ? &p["params"][k] : nullptr;
      if (value == nullptr || !value->is_number()) numeric = false;
    }
    s.numeric.push_back(numeric);
  }
  return s;
}

std::vector<std::string> MetricNames(const Json& result) {
  std::vector<std::string> names;
  for (const Json& p : result["points"]) {
    if (!p.contains("metrics")) continue;
    for (const auto& [k, v] : p["metrics"].items())
      if (std::find(names.begin(), names.end(), k) == names.end()) names.push_back(k);
  }
  return names;
}

Json Finite(const Json& v) {
  if (v.is_number() && std::isfinite(v.get<double>())) return v;
  return nullptr;
}

std::string PlotIndexJson(const std::vector<Plot>& plots, const std::string& href_prefix) {
  Json list = Json::array();
  for (const Plot& p : plots) {
    Json entry = {{"name", p.name}, {"title", p.title}, {"kind", p.kind}, {"marks", p.marks}};
    if (!p.metric.empty()) entry["metric"] = p.metric;
    entry["href"] = href_prefix + p.name;
    list.push_back(std::move(entry));
  }
  return Json{{"plots", list}}.dump();
}

std::string PlotsWithSpecsJson(const std::vector<Plot>& plots) {
  Json list = Json::array();
  for (const Plot& p : plots) {
    Json entry = {{"name", p.name}, {"title", p.title}, {"kind", p.kind}, {"marks", p.marks}};
    if (!p.metric.empty()) entry["metric"] = p.metric;
    entry["spec"] = Json::parse(p.spec_json);
    list.push_back(std::move(entry));
  }
  return Json{{"plots", list}}.dump();
}

const Plot* FindPlot(const std::vector<Plot>& plots, const std::string& name) {
  for (const Plot& p : plots)
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace mcb::report
