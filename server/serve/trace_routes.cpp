#include "serve/trace_routes.h"

#include <charconv>
#include <nlohmann/json.hpp>

#include "mcb/report/trace_plots.h"
#include "mcb/runner/trace.h"

namespace mcb::serve {
namespace {

using httplib::Request;
using httplib::Response;
using Captures = std::vector<std::string>;
using nlohmann::json;

std::optional<std::uint64_t> ParseIndex(const Request& req, const char* name, Response& res) {
  if (!req.has_param(name)) {
    SetError(res, 400, "invalid_parameter",
             std::string("the query parameter ") + name + " (an index from 0) is required", name);
    return std::nullopt;
  }
  const std::string s = req.get_param_value(name);
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) {
    SetError(res, 400, "invalid_parameter",
             std::string(name) + " = \"" + s + "\"; expected an index from 0", name);
    return std::nullopt;
  }
  return v;
}

struct Trace {
  std::string csv;
  std::string robot;
  std::string beacons;  // the scenario's beacon map path, "" when none
  TrialMap map;         // the map the trial built (grid-mapping, rbpf-slam; with_map only), else empty
};

// with_map: also the trial's built map (a built-in grid-mapping or rbpf-slam point: then the
// trial is run here, the cache holding only the CSV).
std::optional<Trace> ComputeTrace(const TraceContext& ctx, TraceCache& cache, const Request& req,
                                  Response& res, const std::string& id, bool with_map = false) {
  auto point = ParseIndex(req, "point", res);
  if (!point) return std::nullopt;
  auto trial = ParseIndex(req, "trial", res);
  if (!trial) return std::nullopt;
  auto job = ctx.store.Get(id);
  if (!job) {
    SetError(res, 404, "not_found", "no job with id \"" + id + "\"");
    return std::nullopt;
  }
  auto plan = ctx.planner.Plan(job->spec);
  if (!plan.ok()) {
    SetError(res, 409, "not_plannable", "job " + id + "'s spec no longer plans: " + Describe(plan.error()));
    return std::nullopt;
  }
  if (*point >= plan->points.size()) {
    SetError(res, 400, "invalid_parameter",
             "point = " + std::to_string(*point) + "; job " + id + " has " +
                 std::to_string(plan->points.size()) + " point(s), 0.." + std::to_string(plan->points.size() - 1),
             "point");
    return std::nullopt;
  }
  if (*trial >= static_cast<std::uint64_t>(plan->trials)) {
    SetError(res, 400, "invalid_parameter",
             "trial = " + std::to_string(*trial) + "; job " + id + " has " + std::to_string(plan->trials) +
                 " trial(s) per point, 0.." + std::to_string(plan->trials - 1),
             "trial");
    return std::nullopt;
  }
  Trace t;
  const json scenario = json::parse(plan->points[*point].scenario_json, nullptr, false);
  if (scenario.is_object()) {
    t.robot = scenario.value("robot", "");
    if (scenario.contains("source") && scenario["source"].is_object())
      t.beacons = scenario["source"].value("beacons", "");
  }
  const std::string key = id + "|" + std::to_string(*point) + "|" + std::to_string(*trial);
  const json filter = json::parse(plan->points[*point].filter_json, nullptr, false);
  const std::string type = filter.is_object() ? filter.value("type", "") : "";
  const FilterInfo* info = ctx.filters.Find(t.robot, type);
  const bool map_here = with_map && (type == "grid-mapping" || type == "rbpf-slam") && info != nullptr &&
                        info->plugin == nullptr;
  if (auto hit = cache.Get(key); hit && !map_here) {
    t.csv = std::move(*hit);
    return t;
  }
  // Built-in estimators: here. Plugins (or a type this service does not know): a child.
  if (info != nullptr && info->plugin == nullptr) {
    auto csv = TraceTrial(*plan, static_cast<std::size_t>(*point), *trial, map_here ? &t.map : nullptr);
    if (!csv.ok()) {
      SetError(res, 422, "trace_failed", "trace of job " + id + ": " + Describe(csv.error()));
      return std::nullopt;
    }
    cache.Put(key, *csv);
    t.csv = std::move(*csv);
    return t;
  }
  TraceLaunch launch;
  launch.executable = ctx.options.worker_executable;
  launch.spec_json = job->spec;
  launch.data_root = ctx.data.dir().string();
  for (const std::string& dir : ctx.options.plugin_dirs) launch.extra_args.insert(launch.extra_args.end(), {"--plugin-dir", dir});
  launch.point = static_cast<std::size_t>(*point);
  launch.trial = *trial;
  launch.memory_limit_bytes = ctx.options.job_memory_limit_bytes;
  launch.timeout = std::chrono::seconds(ctx.options.trace_timeout_s > 0 ? ctx.options.trace_timeout_s : 120);
  TraceOutcome out = RunTraceProcess(launch);
  if (out.status == TraceOutcome::Status::kBadInput) {
    SetError(res, 422, "trace_failed", "trace of job " + id + ": " + out.message);
    return std::nullopt;
  }
  if (out.status != TraceOutcome::Status::kOk) {
    SetError(res, 500, "trace_failed", "trace of job " + id + ": " + out.message);
    return std::nullopt;
  }
  cache.Put(key, out.csv);
  t.csv = std::move(out.csv);
  return t;
}

}  // namespace

std::optional<std::string> TraceCache::Get(const std::string& key) {
  std::lock_guard lock(mutex_);
  for (auto it = entries_.begin(); it != entries_.end(); ++it)
    if (it->first == key) {
      entries_.splice(entries_.begin(), entries_, it);
      return entries_.front().second;
    }
  return std::nullopt;
}

void TraceCache::Put(const std::string& key, std::string csv) {
  std::lock_guard lock(mutex_);
  entries_.emplace_front(key, std::move(csv));
  while (entries_.size() > capacity_) entries_.pop_back();
}

void AddTraceRoutes(Router& router, const TraceContext& ctx, std::shared_ptr<TraceCache> cache) {
  router.Add("GET", "/v1/jobs/{id}/trace", true,
             [ctx, cache](const Request& req, Response& res, const Captures& c) {
               const std::string format = req.has_param("format") ? req.get_param_value("format") : "json";
               if (format != "json" && format != "csv")
                 return SetError(res, 400, "invalid_parameter",
                                 "format = \"" + format + "\"; expected json or csv", "format");
               auto t = ComputeTrace(ctx, *cache, req, res, c[0]);
               if (!t) return;
               if (format == "csv") {
                 res.status = 200;
                 res.set_content(t->csv, "text/csv");
                 return;
               }
               auto j = report::TraceCsvToJson(t->csv);
               if (!j.ok()) return SetError(res, 500, "internal", Describe(j.error()));
               SetJson(res, 200, *j);
             });
  router.Add("GET", "/v1/jobs/{id}/trace/plots", true,
             [ctx, cache](const Request& req, Response& res, const Captures& c) {
               auto t = ComputeTrace(ctx, *cache, req, res, c[0], /*with_map=*/true);
               if (!t) return;
               report::TraceContext tc;
               if (!t->map.empty()) tc.built_map = std::move(t->map);
               tc.robot = t->robot;
               tc.title = "job " + c[0] + ", point " + req.get_param_value("point") + ", trial " +
                          req.get_param_value("trial");
               if (t->robot == "planar") {
                 auto map = ctx.maps.Get("lab-map");
                 if (map.ok()) tc.map = map->placement;
                 if (!t->beacons.empty())
                   if (auto b = ReadBeaconMarks(ctx.data, t->beacons); b.ok()) tc.beacons = std::move(*b);
               }
               auto plots = report::TracePlots(t->csv, tc);
               if (!plots.ok()) return SetError(res, 500, "internal", Describe(plots.error()));
               SetJson(res, 200, report::PlotsWithSpecsJson(*plots));
             });
  router.Add("GET", "/v1/maps/{file}", true, [ctx](const Request&, Response& res, const Captures& c) {
    const std::string& file = c[0];
    const std::string suffix = ".png";
    if (file.size() <= suffix.size() || file.compare(file.size() - suffix.size(), suffix.size(), suffix) != 0)
      return SetError(res, 404, "not_found", "no map image \"" + file + "\"; maps are served as NAME.png (lab-map.png)");
    auto map = ctx.maps.Get(file.substr(0, file.size() - suffix.size()));
    if (!map.ok()) {
      const int status = map.error().code == "not_found" ? 404 : 500;
      return SetError(res, status, map.error().code, Describe(map.error()));
    }
    res.status = 200;
    res.set_header("Cache-Control", "public, max-age=86400");
    res.set_content(map->png, "image/png");
  });
}

}  // namespace mcb::serve
