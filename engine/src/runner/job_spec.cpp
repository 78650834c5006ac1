// Job spec parsing, sweep expansion and point building (DESIGN.md "Job spec").
#include "mcb/runner/job_spec.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "mcb/core/random.h"
#include "mcb/stats/metric_table.h"
#include "core/field_reader.h"
#include "core/json_locate.h"
#include "runner/point_builder.h"
#include "runner/sweep.h"

namespace mcb {
namespace {

using nlohmann::json;

Expected<json> ResolveScenario(const json& spec, const ScenarioCatalog& catalog,
                               std::string* recommended_filter) {
  if (!spec.contains("scenario")) return InputError{"/scenario", "required field is missing"};
  const json& s = spec["scenario"];
  if (s.is_string()) {
    const std::string name = s.get<std::string>();
    const ScenarioEntry* entry = catalog.Find(name);
    if (entry == nullptr) {
      std::string msg = "unknown scenario \"" + name + "\"";
      if (auto near = ClosestMatch(name, catalog.Names()); !near.empty())
        msg += " (did you mean \"" + near + "\"?)";
      msg += "; `mcbench scenarios` lists the bundled ones, or give an inline object";
      return InputError{"/scenario", msg};
    }
    *recommended_filter = entry->recommended_filter_json;
    return json::parse(entry->scenario_json);
  }
  if (!s.is_object())
    return InputError{"/scenario", "expected a bundled scenario name or an object, got " +
                                       JsonTypeName(s)};
  return s;
}

// An error inside a swept field is reported at the spec value that set it (the sweep
// parameter, the `list` point's key or the `oat` center); one inside a whole filter or scenario
// a `list` point gave, at that point's object (/sweep/points/1/filter/..).
InputError AttributeToSweep(InputError err, const SweepPoint& point) {
  for (std::size_t i = 0; i < point.params.size(); ++i) {
    const auto& [path, value] = point.params[i];
    if (path == "filter" || path == "scenario") continue;  // after the dotted paths below
    std::string pointer = "/" + path;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    if (err.where == pointer || err.where.rfind(pointer + "/", 0) == 0) {
      err.message = "swept value " + value + " of \"" + path + "\": " + err.message;
      err.where = i < point.sources.size() ? point.sources[i] : "/sweep/parameters/" + path;
      return err;
    }
  }
  for (const auto& [path, value] : point.params) {
    const std::string pointer = "/" + path;
    if (path != "filter" && path != "scenario") continue;
    if (err.where == pointer || err.where.rfind(pointer + "/", 0) == 0) {
      err.where = point.origin + err.where;
      return err;
    }
  }
  return err;
}

}  // namespace

Expected<SweepDesign> DesignOf(std::string_view spec_json) {
  const json spec = json::parse(spec_json, nullptr, /*allow_exceptions=*/false);
  if (spec.is_discarded()) return InputError{"spec", "not valid JSON"};
  std::uint64_t seed = 0;
  if (spec.contains("seed") && spec["seed"].is_number_unsigned()) seed = spec["seed"].get<std::uint64_t>();
  auto e = ExpandSweep(spec, json::object(), json::object(), seed, std::numeric_limits<std::int64_t>::max());
  if (!e.ok()) return e.error();
  return e->design;
}

Expected<JobPlan> PlanJob(std::string_view spec_text, const DataRoot& data,
                          const ScenarioCatalog& catalog, const JobLimits& limits) {
  DataCache cache;
  return PlanJob(spec_text, data, catalog, limits, cache);
}

namespace {

Expected<JobPlan> PlanParsed(const json& spec, const DataRoot& data, const ScenarioCatalog& catalog,
                             const JobLimits& limits, DataCache& cache,
                             const FilterRegistry* filters) {
  JobPlan plan;
  FieldReader root(spec, "");
  std::int64_t version = 0;
  root.Int("version", &version, 1, 1, /*required=*/true);
  plan.name = "job";
  root.String("name", &plan.name);
  root.Int("trials", &plan.trials, 1, limits.max_trials);
  root.Int("threads", &plan.threads, 1, limits.max_threads);
  std::vector<std::string> metric_names;
  root.StringList("metrics", &metric_names);
  root.Accept("scenario");
  root.Accept("filter");
  root.Accept("sweep");
  root.Accept("seed");
  if (auto err = root.Finish()) return *err;
  if (spec.contains("seed")) {
    const json& s = spec["seed"];
    if (!s.is_number_integer() || (s.is_number_integer() && !s.is_number_unsigned() && s.get<std::int64_t>() < 0))
      return InputError{"/seed", "expected a non-negative integer, got " + JsonTypeName(s)};
    plan.seed = s.get<std::uint64_t>();
  }
  if (metric_names.empty()) {
    for (int m = 0; m < kMetricCount; ++m) plan.metrics.push_back(static_cast<Metric>(m));
  } else {
    std::vector<std::string> all;
    for (const MetricInfo& info : MetricTable())
      if (info.kind == MetricKind::kTrial) all.emplace_back(info.name);
    for (std::size_t i = 0; i < metric_names.size(); ++i) {
      const MetricInfo* info = FindMetricInfo(metric_names[i]);
      if (info == nullptr || info->kind != MetricKind::kTrial) {
        std::string msg = "unknown metric \"" + metric_names[i] + "\"";
        if (info != nullptr)
          msg = "\"" + metric_names[i] + "\" is not a per-trial metric (results report it under failures or timing)";
        else if (auto near = ClosestMatch(metric_names[i], all); !near.empty())
          msg += " (did you mean \"" + near + "\"?)";
        return InputError{"/metrics/" + std::to_string(i), msg};
      }
      const Metric m = info->id;
      if (std::find(plan.metrics.begin(), plan.metrics.end(), m) == plan.metrics.end())
        plan.metrics.push_back(m);
    }
    std::sort(plan.metrics.begin(), plan.metrics.end());
  }

  std::string recommended_filter;
  auto scenario = ResolveScenario(spec, catalog, &recommended_filter);
  if (!scenario.ok()) return scenario.error();
  json filter;
  if (spec.contains("filter")) {
    filter = spec["filter"];
    if (!filter.is_object())
      return InputError{"/filter", "expected an object, got " + JsonTypeName(filter)};
  } else if (!recommended_filter.empty()) {
    filter = json::parse(recommended_filter);
  } else {
    return InputError{"/filter", "required field is missing (this scenario recommends no filter)"};
  }

  auto points = ExpandSweep(spec, *scenario, filter, plan.seed, limits.max_points);
  if (!points.ok()) return points.error();
  if (static_cast<std::int64_t>(points->points.size()) * plan.trials > limits.max_total_trials) {
    return InputError{"/trials", std::to_string(points->points.size()) + " points x " +
                                     std::to_string(plan.trials) + " trials exceeds the limit of " +
                                     std::to_string(limits.max_total_trials) + " trials per job",
                      "too_large"};
  }
  plan.sweep_method = points->method;
  plan.design = points->design;

  const BuildContext ctx{data, cache, filters};
  if (spec.contains("sweep")) {
    // The spec's own scenario and filter are checked too, although every point overrides the
    // swept fields: a bad base value ("sigma_scale": "abc") is an error, not silently unused.
    auto base = BuildRobotPoint(*scenario, filter, ctx);
    if (!base.ok()) return base.error();
  }
  plan.has_truth = true;
  for (const SweepPoint& p : points->points) {
    auto runner = BuildRobotPoint(p.scenario, p.filter, ctx);
    if (!runner.ok()) return AttributeToSweep(runner.error(), p);
    plan.has_truth = plan.has_truth && (*runner)->has_truth();
    plan.points.push_back(PointPlan{p.params, p.scenario.dump(), p.filter.dump(), *runner});
  }
  double work = 0;
  for (const PointPlan& p : plan.points)
    work += static_cast<double>(p.runner->CostPerTrial()) * static_cast<double>(plan.trials);
  if (work > limits.max_particle_steps) {
    return InputError{"/trials", "the job needs about " + Num(work) + " particle-steps; the limit is " +
                                     Num(limits.max_particle_steps) + " (fewer trials, particles or points)",
                      "too_large"};
  }
  plan.spec_json = spec.dump();
  return plan;
}

}  // namespace

Expected<JobPlan> PlanJob(std::string_view spec_text, const DataRoot& data,
                          const ScenarioCatalog& catalog, const JobLimits& limits,
                          DataCache& cache, const FilterRegistry* filters) {
  if (spec_text.size() > limits.max_spec_bytes) {
    return InputError{"", "spec is " + std::to_string(spec_text.size()) + " bytes; the limit is " +
                              std::to_string(limits.max_spec_bytes), "too_large"};
  }
  auto spec = ParseUserJson(spec_text);
  if (!spec.ok()) return spec.error();
  try {
    return PlanParsed(*spec, data, catalog, limits, cache, filters);
  } catch (const json::exception& e) {
    // A backstop: the readers check types before they convert, so this is a bug in a check,
    // reported as bad input (never a crash or a 500) without naming a field it cannot know.
    return InputError{"", std::string("the spec has a value of an unexpected type or range: ") + e.what()};
  }
}

}  // namespace mcb
