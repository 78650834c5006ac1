#pragma once
// One job's worker process, as the service sees it: `EXE worker --db PATH --job ID
// [--data ROOT] [--threads N] --report-fd 3 EXTRA...` started with fork/exec, its report pipe
// (worker_protocol.h) on fd 3, stdout sent to the service's stderr, every other descriptor
// closed, signals unblocked, RLIMIT_AS set when a memory limit is given, and SIGKILL as its
// parent-death signal (a service that dies takes its workers with it; the jobs stay `running`
// in the store and the next start resumes them).
//
// Not thread-safe: one thread (the job queue's runner of that job) owns it.
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "serve/worker_protocol.h"

namespace mcb::serve {

struct WorkerLaunch {
  std::string executable;              // "/proc/self/exe" in the service
  std::string db_path, job_id, data_root;
  int threads = 0;
  std::vector<std::string> extra_args;  // forwarded as they are (e.g. --plugin-dir DIR)
  std::uint64_t memory_limit_bytes = 0; // RLIMIT_AS; 0: none
};

// How a worker ended, as waitpid tells it.
struct WorkerExit {
  bool signaled = false;
  int code = 0;  // the exit status, or the signal number when signaled
};

// "SIGSEGV", "SIGKILL", ... ("signal N" for others).
std::string SignalName(int signal);

class WorkerProcess {
 public:
  // Starts the worker; nullopt with *error set when fork/pipe fails.
  static std::optional<WorkerProcess> Start(const WorkerLaunch& command, std::string* error);
  WorkerProcess(WorkerProcess&& other) noexcept;
  WorkerProcess& operator=(WorkerProcess&&) = delete;
  WorkerProcess(const WorkerProcess&) = delete;
  ~WorkerProcess();  // SIGKILL and reap if still running

  pid_t pid() const { return pid_; }
  // Reads what the worker wrote, waiting at most `wait`. False once the pipe is closed (the
  // worker exited or closed it) and everything has been read.
  bool Poll(std::chrono::milliseconds wait);
  const WorkerReport& report() const { return parser_.report(); }
  void Signal(int signal);  // no-op once reaped
  // Blocks until the worker has exited (after Poll returned false, this is immediate).
  WorkerExit Wait();

 private:
  WorkerProcess(pid_t pid, int fd) : pid_(pid), fd_(fd) {}
  pid_t pid_ = -1;
  int fd_ = -1;
  bool reaped_ = false;
  WorkerReportParser parser_;
};

}  // namespace mcb::serve
