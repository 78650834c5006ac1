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
