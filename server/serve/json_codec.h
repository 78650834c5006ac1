#pragma once
// The JSON the HTTP API speaks, apart from result documents (result_json.h writes those):
//   error:  {"error": {"code": "invalid_spec", "message": "...", "field": "/filter/particles"}}
//           (field is null when no single field is to blame)
//   job:    {"id", "name", "status", "progress": {"trials_done", "trials_total", "fraction",
//            "eta_s"}, "created_at", "started_at", "finished_at" (ISO 8601 UTC or null),
//            "error" (text or null), "cancel_requested", "worker_pid", "store_error" (a
//            transition the store refused and that is being retried, or null),
//            "executor" ("local" | "slurm"), "links": {"self", "result", "cancel"}, and while
//            a slurm job runs "slurm": {"shard_count", "work_dir", "arrays", "max_attempts",
//            "shards": [{"index", "slurm_job", "state", "attempts", "trials"}]}}
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "mcb/core/input_error.h"
#include "serve/job_queue.h"
#include "serve/job_store.h"

namespace mcb::serve {

struct HttpError {
  int status = 500;
  std::string code;
  std::string message;
  std::optional<std::string> field;
};

std::string ErrorBody(const HttpError& e);
// A spec's InputError as the API reports it: malformed JSON 400, an over-size spec 413, any
// other invalid spec (including sweeps over the limits) 422.
HttpError FromSpecError(const InputError& e);

nlohmann::ordered_json JobLinks(const std::string& id);
// `live` (when the job is running here) overrides the stored progress.
nlohmann::ordered_json JobToJson(const JobRecord& job, const std::optional<LiveProgress>& live);

}  // namespace mcb::serve
