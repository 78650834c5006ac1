#pragma once
// Persists finished trials in batches: the runner's on_trial callback (worker threads,
// concurrently) hands each outcome to Add(); one writer thread commits whatever has gathered
// every `interval` or every `batch_size` rows, in one transaction. After a crash at most the
// last interval's trials are lost, and a resumed job simply runs those again (same streams,
// same outcomes), so the final result does not change.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "serve/event_log.h"
#include "serve/job_store.h"

namespace mcb::serve {

class TrialWriter {
 public:
  TrialWriter(JobStore& store, EventLog& log,
              std::chrono::milliseconds interval = std::chrono::milliseconds(200),
              std::size_t batch_size = 1000);
  ~TrialWriter();  // writes what is pending, then stops
  TrialWriter(const TrialWriter&) = delete;
  TrialWriter& operator=(const TrialWriter&) = delete;

  void Add(TrialRow row);  // thread-safe, never blocks on the database
  // Blocks until every row added before the call has been committed (or failed and logged).
  void Flush();

 private:
  void Loop();

  JobStore& store_;
  EventLog& log_;
  const std::chrono::milliseconds interval_;
  const std::size_t batch_size_;
  std::mutex mutex_;
  std::condition_variable wake_, written_cv_;
  std::vector<TrialRow> pending_;
  std::uint64_t added_ = 0, written_ = 0;
  bool flush_requested_ = false, stop_ = false;
  std::thread thread_;  // last: starts after the members above exist
};

}  // namespace mcb::serve
