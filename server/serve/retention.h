#pragma once
// The store's retention policy, applied in the background: every `interval` (and once at
// start) the finished jobs (succeeded, failed, cancelled) that finished more than
// `retain_days` ago, and the oldest finished jobs beyond `max_jobs` finished jobs in all, are
// deleted with their results, and the pages they held are given back to the file system
// (JobStore::ReclaimSpace). Queued and running jobs are never purged. 0 turns a bound off.
// Each pass that deletes something is logged ("purged").
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

#include "serve/event_log.h"
#include "serve/job_store.h"

namespace mcb::serve {

struct RetentionPolicy {
  std::int64_t retain_days = 30;
  std::int64_t max_jobs = 10'000;
  std::chrono::milliseconds interval{60'000};
};

class Retention {
 public:
  Retention(JobStore& store, EventLog& log, RetentionPolicy policy);
  ~Retention();  // stops the thread
  Retention(const Retention&) = delete;
  Retention& operator=(const Retention&) = delete;

  // One pass now (the thread calls it); returns the jobs purged, -1 when the store failed.
  std::int64_t RunOnce();

 private:
  void Loop();

  JobStore& store_;
  EventLog& log_;
  const RetentionPolicy policy_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;  // last
};

}  // namespace mcb::serve
