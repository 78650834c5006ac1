#include "serve/json_codec.h"

#include "mcb/core/printable.h"
#include "serve/event_log.h"

namespace mcb::serve {
namespace {

using nlohmann::ordered_json;

ordered_json OptTime(const std::optional<std::int64_t>& ms) {
  return ms ? ordered_json(IsoTime(*ms)) : ordered_json(nullptr);
}

}  // namespace

std::string ErrorBody(const HttpError& e) {
  ordered_json body = {{"error",
                        {{"code", e.code},
                         {"message", Printable(e.message)},  // it may echo input: one line
                         {"field", e.field ? ordered_json(Printable(*e.field)) : ordered_json(nullptr)}}}};
  return body.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
}

HttpError FromSpecError(const InputError& e) {
  HttpError h;
  h.code = e.code.empty() ? "invalid_spec" : e.code;
  h.message = e.message;
  if (!e.where.empty()) h.field = e.where;
  if (e.code == "malformed_json") {
    h.status = 400;
    h.message = e.where + ": " + e.message;  // where is "line L, column C", not a field
    h.field.reset();
  } else if (e.code == "too_large" && e.where.empty()) {
    h.status = 413;
  } else {
    h.status = 422;
  }
  return h;
}

ordered_json JobLinks(const std::string& id) {
  const std::string self = "/v1/jobs/" + id;
  return {{"self", self}, {"result", self + "/result"}, {"cancel", self + "/cancel"}};
}

ordered_json JobToJson(const JobRecord& job, const std::optional<LiveProgress>& running) {
  // A finished job in the store is finished: its queue entry may live a moment longer (the
  // transition's log line, a retried write's error being cleared), but nothing of it is shown.
  const std::optional<LiveProgress> live = IsFinished(job.status) ? std::nullopt : running;
  std::uint64_t done = static_cast<std::uint64_t>(std::max<std::int64_t>(0, job.trials_done));
  std::uint64_t total = static_cast<std::uint64_t>(std::max<std::int64_t>(0, job.trials_total));
  ordered_json eta = nullptr;
  if (live) {
    done = live->trials_done;
    total = live->trials_total > 0 ? live->trials_total : total;
    if (live->eta_s) eta = *live->eta_s;
  }
  if (job.status == JobStatus::kSucceeded) eta = 0.0;
  const double fraction = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 0.0;
  ordered_json out = {{"id", job.id},
          {"name", job.name},
          {"status", StatusName(job.status)},
          {"progress",
           {{"trials_done", done}, {"trials_total", total}, {"fraction", fraction}, {"eta_s", eta}}},
          {"created_at", IsoTime(job.created_ms)},
          {"started_at", OptTime(job.started_ms)},
          {"finished_at", OptTime(job.finished_ms)},
          {"error", job.error ? ordered_json(*job.error) : ordered_json(nullptr)},
          {"cancel_requested", live ? live->cancel_requested : false},
          {"worker_pid",
           live && live->worker_pid > 0 ? ordered_json(live->worker_pid) : ordered_json(nullptr)},
          {"store_error",
           live && live->store_error ? ordered_json(*live->store_error) : ordered_json(nullptr)},
          {"executor", job.executor},
          {"links", JobLinks(job.id)}};
  // An executor's own live status (the slurm executor's shards) under its name.
  if (live && !live->executor_detail.is_null()) out[job.executor] = live->executor_detail;
  return out;
}

}  // namespace mcb::serve
