#pragma once
// A job transition that must reach the store: retried with backoff until the database takes
// it (a full disk, an I/O error or a lock held elsewhere usually pass), so a job never stays
// "running" in the store while the service thinks it finished, and nothing is logged as done
// before it is stored. Before each retry the WAL is checkpointed and truncated, which gives
// back its space once the disk has room again; no restart is needed.
//
// Each failure is logged ("store_error"), counted in /metrics (mcbench_store_write_failures_total,
// mcbench_store_writes_retrying) and passed to `on_error` (the job's status shows it); a later
// success is logged ("store_recovered") and clears it (on_error("")).
#include <chrono>
#include <functional>
#include <string>

#include "serve/event_log.h"
#include "serve/job_store.h"
#include "serve/metrics.h"

namespace mcb::serve {

struct StoreRetryPolicy {
  std::chrono::milliseconds first_delay{100};
  std::chrono::milliseconds max_delay{5000};
};

// `write(&error)` is the store call; `what` names it in the log ("finish", "mark_running").
// Returns true once it succeeded, false when `give_up()` became true first (a shutdown: the
// store then still holds the job's previous state, which the next start resumes).
bool RetryStoreWrite(JobStore& store, EventLog& log, Metrics& metrics, const std::string& job_id,
                     const std::string& what, const std::function<bool(std::string*)>& write,
                     const std::function<bool()>& give_up,
                     const std::function<void(const std::string&)>& on_error,
                     StoreRetryPolicy policy = {});

}  // namespace mcb::serve
