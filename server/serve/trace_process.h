#pragma once
// A trace (GET /v1/jobs/{id}/trace) computed in a child process: `EXE trace SPEC --point P
// --trial K -o OUT --data ROOT EXTRA...` (the same binary, the same code as `mcbench trace`),
// so an estimator plugin that crashes, loops or exhausts memory kills the child, never the
// service. The child gets the job memory limit (RLIMIT_AS), SIGKILL as its parent-death
// signal, and is killed after `timeout`. Spec and output live in a private temp directory,
// removed afterwards. Blocks the calling thread (a request handler) until the child is done.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace mcb::serve {

struct TraceLaunch {
  std::string executable;      // "/proc/self/exe" in the service
  std::string spec_json;       // the job's spec
  std::string data_root;
  std::vector<std::string> extra_args;  // e.g. --plugin-dir DIR
  std::size_t point = 0;
  std::uint64_t trial = 0;
  std::uint64_t memory_limit_bytes = 0;  // 0: none
  std::chrono::seconds timeout{120};
};

struct TraceOutcome {
  enum class Status { kOk, kBadInput, kFailed } status = Status::kFailed;
  std::string csv;      // kOk: the trace
  std::string message;  // otherwise: what happened ("the trace process was killed by SIGSEGV")
};

TraceOutcome RunTraceProcess(const TraceLaunch& launch);

}  // namespace mcb::serve
