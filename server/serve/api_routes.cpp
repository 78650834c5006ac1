// Handlers of the HTTP API: thin, parse -> PlanJob / store / queue -> JSON.
#include "serve/api_routes.h"

#include <algorithm>
#include <charconv>
#include <string_view>

#include "mcb/runner/filter_listing.h"
#include "mcb/runner/job_spec.h"
#include "mcb/runner/monte_carlo.h"
#include "serve/json_codec.h"
#include "serve/store_schema.h"

namespace mcb::serve {
namespace {

using nlohmann::ordered_json;
using httplib::Request;
using httplib::Response;
using Captures = std::vector<std::string>;

constexpr int kDefaultPageSize = 20;
constexpr int kMaxPageSize = 100;
constexpr std::size_t kMaxIdempotencyKeyBytes = 200;
// Specs nest a few levels; a body nested thousands deep could exhaust a thread's stack in
// recursive JSON code further on, so it is refused before it is parsed.
constexpr int kMaxJsonDepth = 64;

// The deepest nesting of arrays and objects in JSON text (strings skipped), cut off past `limit`.
int JsonDepth(std::string_view text, int limit) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > limit) return deepest;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

std::string Dump(const ordered_json& j) {
  return j.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
}

std::optional<long long> ParseInt(const std::string& s) {
  long long v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

void NotFound(Response& res, const std::string& id) {
  SetError(res, 404, "not_found", "no job with id \"" + id + "\"");
}

ordered_json JobView(const ApiContext& ctx, const JobRecord& job) {
  return JobToJson(job, ctx.queue.Live(job.id));
}

void SubmitJob(const ApiContext& ctx, const Request& req, Response& res) {
  if (req.body.size() > ctx.options.max_body_bytes) {
    SetError(res, 413, "too_large", "request body is " + std::to_string(req.body.size()) +
                                        " bytes; the limit is " +
                                        std::to_string(ctx.options.max_body_bytes));
    return;
  }
  std::optional<std::string> key;
  if (req.has_header("Idempotency-Key")) {
    key = req.get_header_value("Idempotency-Key");
    if (key->empty() || key->size() > kMaxIdempotencyKeyBytes) {
      SetError(res, 400, "invalid_header",
               "Idempotency-Key must be 1 to " + std::to_string(kMaxIdempotencyKeyBytes) +
                   " bytes, got " + std::to_string(key->size()),
               "Idempotency-Key");
      return;
    }
  }
  if (JsonDepth(req.body, kMaxJsonDepth) > kMaxJsonDepth) {
    SetError(res, 422, "invalid_spec",
             "the spec nests arrays/objects more than " + std::to_string(kMaxJsonDepth) +
                 " levels deep");
    return;
  }
  auto plan = ctx.planner.Plan(req.body);
  if (!plan.ok()) {
    const HttpError e = FromSpecError(plan.error());
    SetJson(res, e.status, ErrorBody(e));
    return;
  }
  NewJob job{plan->name, plan->spec_json,
             plan->trials * static_cast<std::int64_t>(plan->points.size()), NowMs(), key};
  const JobQueue::Submitted s = ctx.queue.Submit(job);
  switch (s.outcome) {
    case JobQueue::Outcome::kAccepted:
    case JobQueue::Outcome::kReplayed: {
      const ordered_json body = {{"id", s.job->id},
                                 {"status", StatusName(s.job->status)},
                                 {"links", JobLinks(s.job->id)}};
      res.set_header("Location", "/v1/jobs/" + s.job->id);
      if (s.outcome == JobQueue::Outcome::kReplayed) res.set_header("Idempotent-Replayed", "true");
      SetJson(res, s.outcome == JobQueue::Outcome::kAccepted ? 202 : 200, Dump(body));
      return;
    }
    case JobQueue::Outcome::kConflict:
      SetError(res, 422, "idempotency_conflict",
               "Idempotency-Key \"" + *key + "\" was used for job " + s.job->id +
                   " with a different spec; use a new key for a new job",
               "Idempotency-Key");
      return;
    case JobQueue::Outcome::kQueueFull:
      res.set_header("Retry-After", std::to_string(ctx.queue.RetryAfterSeconds()));
      SetError(res, 429, "queue_full",
               "the queue holds its limit of " + std::to_string(ctx.options.max_queue) +
                   " jobs; retry later");
      return;
    case JobQueue::Outcome::kStoreError:
      SetError(res, 503, "store_unavailable", s.error);
      return;
  }
}

void ListJobs(const ApiContext& ctx, const Request& req, Response& res) {
  std::optional<JobStatus> status;
  if (req.has_param("status")) {
    const std::string name = req.get_param_value("status");
    status = StatusFromName(name);
    if (!status) {
      SetError(res, 400, "invalid_parameter",
               "status = \"" + name + "\"; expected queued, running, succeeded, failed or cancelled",
               "status");
      return;
    }
  }
  int page_size = kDefaultPageSize;
  if (req.has_param("page_size")) {
    const auto v = ParseInt(req.get_param_value("page_size"));
    if (!v || *v < 1 || *v > kMaxPageSize) {
      SetError(res, 400, "invalid_parameter",
               "page_size = \"" + req.get_param_value("page_size") + "\"; expected an integer from 1 to " +
                   std::to_string(kMaxPageSize),
               "page_size");
      return;
    }
    page_size = static_cast<int>(*v);
  }
  std::int64_t before = 0;
  if (req.has_param("page_token") && !req.get_param_value("page_token").empty()) {
    const auto v = ParseInt(req.get_param_value("page_token"));
    if (!v || *v < 1) {
      SetError(res, 400, "invalid_parameter",
               "page_token = \"" + req.get_param_value("page_token") +
                   "\" is not a token this server gave out",
               "page_token");
      return;
    }
    before = *v;
  }
  auto jobs = ctx.store.List(status, before, page_size + 1);
  ordered_json next = nullptr;
  if (static_cast<int>(jobs.size()) > page_size) {
    jobs.resize(static_cast<std::size_t>(page_size));
    next = std::to_string(jobs.back().seq);
  }
  ordered_json list = ordered_json::array();
  for (const JobRecord& j : jobs) list.push_back(JobView(ctx, j));
  SetJson(res, 200, Dump({{"jobs", list}, {"next_page_token", next}}));
}

void GetJob(const ApiContext& ctx, Response& res, const std::string& id) {
  auto job = ctx.store.Get(id);
  if (!job) return NotFound(res, id);
  SetJson(res, 200, Dump(JobView(ctx, *job)));
}

void GetResult(const ApiContext& ctx, const Request& req, Response& res, const std::string& id) {
  const std::string format = req.has_param("format") ? req.get_param_value("format") : "json";
  if (format != "json" && format != "csv") {
    SetError(res, 400, "invalid_parameter", "format = \"" + format + "\"; expected json or csv",
             "format");
    return;
  }
  auto job = ctx.store.Get(id);
  if (!job) return NotFound(res, id);
  if (!IsFinished(job->status)) {
    SetError(res, 409, "not_finished",
             "job " + id + " is " + std::string(StatusName(job->status)) +
                 "; its result is available once it has finished");
    return;
  }
  if (!job->has_result) {
    SetError(res, 409, "no_result",
             "job " + id + " is " + std::string(StatusName(job->status)) + " without a result" +
                 (job->error ? ": " + *job->error : std::string(" (cancelled before it ran)")));
    return;
  }
  if (format == "csv") {
    res.status = 200;
    res.set_content(ctx.store.ResultCsv(id).value_or(""), "text/csv");
  } else {
    SetJson(res, 200, ctx.store.ResultJson(id).value_or(""));
  }
}

void CancelJob(const ApiContext& ctx, Response& res, const std::string& id) {
  switch (ctx.queue.Cancel(id)) {
    case JobQueue::CancelOutcome::kNotFound:
      return NotFound(res, id);
    case JobQueue::CancelOutcome::kStopping:
      ctx.queue.WaitWhileRunning(id, std::chrono::seconds(3));
      break;
    case JobQueue::CancelOutcome::kCancelled:
      break;
    case JobQueue::CancelOutcome::kStoreError:
      res.set_header("Retry-After", "1");
      SetError(res, 503, "store_unavailable",
               "the store refused to record the cancellation of job " + id + " (see the log); retry");
      return;
    case JobQueue::CancelOutcome::kAlreadyFinished: {
      auto job = ctx.store.Get(id);
      if (job && job->status != JobStatus::kCancelled) {
        SetError(res, 409, "already_finished",
                 "job " + id + " has already " + std::string(StatusName(job->status)));
        return;
      }
      break;
    }
  }
  auto job = ctx.store.Get(id);
  if (!job) return NotFound(res, id);
  SetJson(res, IsFinished(job->status) ? 200 : 202, Dump(JobView(ctx, *job)));
}

// DELETE /v1/jobs/{id}?purge=true: cancels the job if it still runs, then deletes it with its
// result from the store (retention.h purges by policy; this is one job now).
void PurgeJob(const ApiContext& ctx, const Request& req, Response& res, const std::string& id) {
  const std::string purge = req.get_param_value("purge");
  if (purge != "true" && purge != "false") {
    SetError(res, 400, "invalid_parameter", "purge = \"" + purge + "\"; expected true or false",
             "purge");
    return;
  }
  if (purge == "false") return CancelJob(ctx, res, id);
  auto job = ctx.store.Get(id);
  if (!job) return NotFound(res, id);
  if (!IsFinished(job->status)) {
    if (ctx.queue.Cancel(id) == JobQueue::CancelOutcome::kStopping)
      ctx.queue.WaitWhileRunning(id, std::chrono::seconds(3));
    job = ctx.store.Get(id);
    if (job && !IsFinished(job->status)) {
      res.set_header("Retry-After", "1");
      SetError(res, 409, "still_running",
               "job " + id + " is being cancelled and has not stopped yet; retry the purge");
      return;
    }
  }
  std::string error;
  if (!ctx.store.Purge(id, &error)) {
    if (!ctx.store.Get(id)) return NotFound(res, id);
    SetError(res, 503, "store_unavailable", "cannot purge job " + id + ": " + error);
    return;
  }
  std::string ignored;
  ctx.store.ReclaimSpace(&ignored);
  SetJson(res, 200, Dump({{"id", id}, {"purged", true}}));
}

}  // namespace

void AddApiRoutes(Router& router, const ApiContext& ctx) {
  router.Add("POST", "/v1/jobs", true,
             [ctx](const Request& req, Response& res, const Captures&) { SubmitJob(ctx, req, res); });
  router.Add("GET", "/v1/jobs", true,
             [ctx](const Request& req, Response& res, const Captures&) { ListJobs(ctx, req, res); });
  router.Add("GET", "/v1/jobs/{id}", true,
             [ctx](const Request&, Response& res, const Captures& c) { GetJob(ctx, res, c[0]); });
  router.Add("DELETE", "/v1/jobs/{id}", true,
             [ctx](const Request& req, Response& res, const Captures& c) {
               if (!req.has_param("purge")) return CancelJob(ctx, res, c[0]);
               PurgeJob(ctx, req, res, c[0]);
             });
  router.Add("GET", "/v1/jobs/{id}/result", true,
             [ctx](const Request& req, Response& res, const Captures& c) {
               GetResult(ctx, req, res, c[0]);
             });
  router.Add("POST", "/v1/jobs/{id}/cancel", true,
             [ctx](const Request&, Response& res, const Captures& c) { CancelJob(ctx, res, c[0]); });
  router.Add("GET", "/v1/scenarios", true, [ctx](const Request&, Response& res, const Captures&) {
    ordered_json list = ordered_json::array();
    for (const auto& e : ctx.catalog.entries())
      list.push_back({{"name", e.name}, {"robot", e.robot}, {"description", e.description},
                      {"scenario", ordered_json::parse(e.scenario_json)}});
    SetJson(res, 200, Dump({{"scenarios", list}}));
  });
  // The listing cannot change while the service runs (plugins load at start): render it once.
  const std::string filters = FiltersJson(ctx.filters);
  router.Add("GET", "/v1/filters", true,
             [filters](const Request&, Response& res, const Captures&) {
               SetJson(res, 200, filters);
             });
  const EngineInfo engine = CurrentEngineInfo(0);
  router.Add("GET", "/v1/health", false, [ctx, engine](const Request&, Response& res, const Captures&) {
    SetJson(res, 200, Dump({{"status", "ok"},
                            {"version", engine.version},
                            {"git_revision", engine.git_revision},
                            {"schema_version", kSchemaVersion},
                            {"queue_length", ctx.queue.QueueLength()},
                            {"running", ctx.queue.RunningCount()},
                            {"workers", ctx.options.workers}}));
  });
  router.Add("GET", "/metrics", false, [ctx](const Request&, Response& res, const Captures&) {
    res.status = 200;
    res.set_content(ctx.metrics.Render(ctx.store.CountByStatus(), ctx.queue.QueueLength(),
                                       ctx.queue.RunningCount()),
                    "text/plain; version=0.0.4");
  });
}

}  // namespace mcb::serve
