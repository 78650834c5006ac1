#pragma once
// Where a job's trials run. The job queue (job_queue.h) owns a job's transitions and stores
// its outcome; an executor only runs it. The default, local executor is the queue's own
// worker-process path (`mcbench worker` per job, worker_process.h), used when
// QueueOptions::executor is null. Another executor (slurm_executor.h) plugs in here: Run() is
// called on a runner thread with the job marked running, and returns when the job has an
// outcome, or when the queue asks it to stop for a shutdown (kCheckpoint: the job stays
// `running` in the store and the next start calls Run() again, which must pick up where it is).
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "serve/job_store.h"

namespace mcb::serve {

// Shared with the queue while Run() runs: the executor writes progress, the queue sets the
// stop flags (cancel: stop now; user_cancel: and the job is cancelled, not checkpointed).
struct ExecutionControl {
  const std::atomic<bool>& cancel;
  const std::atomic<bool>& user_cancel;
  std::atomic<std::uint64_t>& trials_done;
};

struct ExecutionOutcome {
  enum class Kind { kSucceeded, kFailed, kCancelled, kCheckpoint };
  Kind kind = Kind::kFailed;
  std::optional<std::string> error;                               // kFailed
  std::optional<std::pair<std::string, std::string>> result;      // JSON and CSV (kSucceeded)
};

class Executor {
 public:
  virtual ~Executor() = default;
  virtual const char* name() const = 0;  // stored as jobs.executor and shown in the job status
  virtual ExecutionOutcome Run(const JobRecord& job, ExecutionControl& control) = 0;
  // Executor-specific live status of a job it runs (null when none), shown under the
  // executor's name in GET /v1/jobs/{id}.
  virtual nlohmann::ordered_json Describe(const std::string& job_id) = 0;
  // A job cancelled while queued (e.g. resumed after a restart, not yet picked up): stops
  // whatever of it still runs elsewhere.
  virtual void CancelQueued(const std::string& job_id) = 0;
};

}  // namespace mcb::serve
