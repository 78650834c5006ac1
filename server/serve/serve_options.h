#pragma once
// Options of `mcbench serve` (server/cli_serve.cpp parses them; defaults are the documented
// ones). The limits keep one request or job from exhausting the machine.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mcb/runner/job_spec.h"

namespace mcb::serve {

struct ServeOptions {
  std::string host = "127.0.0.1";
  int port = 8080;                      // 0: any free port
  std::string db_path = "var/mcbench.db";
  std::string token;                    // "": no authentication
  int workers = 1;                      // jobs at once
  std::size_t max_queue = 64;           // queued jobs before 429
  std::size_t max_body_bytes = 1 << 20; // request bodies (413 above)
  int threads = 0;                      // engine threads per job; 0: the spec's or every core
  JobLimits limits = DefaultServeLimits();
  // Each job runs in a worker process: `worker_executable worker ... worker_args...`.
  std::string worker_executable = "/proc/self/exe";
  std::vector<std::string> worker_args;
  std::vector<std::string> plugin_dirs;  // --plugin-dir: loaded here and by every worker  // forwarded to every worker (e.g. --plugin-dir DIR)
  std::int64_t job_timeout_s = 0;        // a run longer than this fails its job; 0: none
  std::uint64_t job_memory_limit_bytes = 0;  // RLIMIT_AS of each worker; 0: none
  // Connections (http_front.h): a whole request must arrive within request_timeout_ms; an
  // idle kept-alive connection is closed after keep_alive_timeout_ms, or first when a limit
  // is reached.
  std::int64_t request_timeout_ms = 10'000;
  std::int64_t keep_alive_timeout_ms = 5'000;
  std::size_t max_connections = 256;
  std::size_t max_connections_per_client = 64;
  // Retention (retention.h): finished jobs older than retain_days, and the oldest finished
  // jobs past max_jobs in all, are purged in the background. 0: no limit.
  std::int64_t retain_days = 30;
  std::int64_t max_jobs = 10'000;
  std::int64_t retention_interval_ms = 60'000;  // how often the purge runs
  // --executor: "local" (a worker process per job) or "slurm" (a job array per job; the
  // slurm_* fields, serve/slurm_executor.h).
  std::string executor = "local";
  std::string slurm_partition;
  int slurm_shards = 0;                      // 0: from slurm_trials_per_shard
  std::int64_t slurm_trials_per_shard = 10'000;
  std::string slurm_work_dir;                // "": slurm/ beside the database
  int slurm_max_attempts = 3;
  int slurm_poll_ms = 2000;
  int slurm_cpus_per_task = 1;
  std::string slurm_time;
  // The dashboard's files (index.html, app.js, vendor/...); "": <dir of the executable>/web.
  std::string web_dir;
  // A trace (GET /v1/jobs/{id}/trace) runs in a child process killed after this long.
  std::int64_t trace_timeout_s = 120;

  static JobLimits DefaultServeLimits() {
    JobLimits l;
    l.max_trials = 100'000;        // per sweep point
    l.max_points = 1'000;          // sweep points per job
    l.max_total_trials = 1'000'000;
    l.max_threads = 256;
    l.max_spec_bytes = 1 << 20;
    return l;
  }
};

}  // namespace mcb::serve
