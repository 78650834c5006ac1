#pragma once
// What a job's worker process (`mcbench worker`) tells the service, over a pipe (the worker's
// --report-fd). One message per frame; a frame is a line "TAG ARGS\n", and R/C frames are
// followed by exactly <bytes> bytes of payload:
//   S <trials_total> <trials_reused>   planned; the job starts (sent once, first)
//   P <trials_done>                    progress, every ~100 ms and once at the end
//   E <message>                        the job failed (one line); the worker then exits non-zero
//   R <bytes>\n<result JSON>           the job ran to its end (or stopped on SIGTERM)
//   C <bytes>\n<trials CSV>            sent right after R
// Trials themselves go to the store (TrialWriter), not through the pipe.
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

namespace mcb::serve {

// The worker's side: thread-safe writes of whole frames. A failed write (the service is gone)
// is ignored: the worker is then killed by its parent-death signal.
class WorkerReporter {
 public:
  explicit WorkerReporter(int fd) : fd_(fd) {}
  void Started(std::uint64_t trials_total, std::uint64_t trials_reused);
  void Progress(std::uint64_t trials_done);
  void Error(std::string_view message);  // newlines become spaces
  void Result(const std::string& result_json, const std::string& trials_csv);

 private:
  void WriteAll(std::string_view bytes);
  std::mutex mutex_;
  const int fd_;
};

// The service's side: feed it bytes as they arrive; it keeps what the worker has said so far.
struct WorkerReport {
  bool started = false;
  std::uint64_t trials_total = 0, trials_reused = 0, trials_done = 0;
  std::optional<std::string> error;
  std::optional<std::string> result_json, trials_csv;
};

class WorkerReportParser {
 public:
  // Consumes `bytes`; returns false on a malformed frame (the rest is then ignored).
  bool Feed(std::string_view bytes);
  const WorkerReport& report() const { return report_; }

 private:
  bool ParseOne();  // false when the buffer holds no complete frame
  std::string buffer_;
  WorkerReport report_;
  bool broken_ = false;
};

}  // namespace mcb::serve
