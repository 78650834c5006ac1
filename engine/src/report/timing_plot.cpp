// `timing`: trials per second of each point, and particle-steps per second when the filter has
// particles (marks: one bar per point).
#include "report/plot_json.h"

namespace mcb::report {
namespace {

void AddOne(const Json& result, const std::string& field, const std::string& title,
            const std::string& axis, std::vector<Plot>* out) {
  Json rows = Json::array();
  for (const Json& p : result["points"]) {
    if (!p.contains("timing")) continue;
    const Json v = Finite(p["timing"].value(field, Json()));
    if (v.is_null() || v.get<double>() <= 0) continue;
    rows.push_back({{"label", PointLabel(p)}, {"value", v}});
  }
  if (rows.empty()) return;
  const std::string name = "timing-" + field;
  Json spec = SpecSkeleton(name, "timing", title, "per point; timings depend on the machine and its load",
                           rows.size());
  spec["data"] = {{"values", rows}};
  spec["name"] = "primary";
  spec["mark"] = {{"type", "bar"}};
  spec["encoding"] = {
      {"x", {{"field", "label"}, {"type", "nominal"}, {"title", "point"}, {"sort", nullptr}}},
      {"y", {{"field", "value"}, {"type", "quantitative"}, {"title", axis}}},
      {"tooltip", Json::array({{{"field", "label"}, {"title", "point"}},
                               {{"field", "value"}, {"format", ".4g"}}})}};
  out->push_back(MakePlot(name, "timing", title, rows.size(), spec, ""));
}

}  // namespace

void AddTimingPlots(const Json& result, const SweepShape& s, std::vector<Plot>* out) {
  (void)s;
  AddOne(result, "trials_per_s", "Trials per second", "trials_per_s (1/s)", out);
  AddOne(result, "particle_steps_per_s", "Particle-steps per second", "particle_steps_per_s (1/s)", out);
}

}  // namespace mcb::report
