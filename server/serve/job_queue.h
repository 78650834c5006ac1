#pragma once
// The bounded job queue and its worker pool. Submit() stores the job (status queued) before it
// returns, so an accepted job survives any crash; `workers` threads take jobs in submission
// order and run each with RunJob on `threads` engine threads (0: every core). Progress lives in
// memory (atomics) and in the store (trials, in batches, via TrialWriter).
//
// Resume: Start() re-queues every queued or running job found in the store, oldest first; a job
// is re-planned from its stored spec with PlanJob and its stored trials are passed to RunJob as
// RunOptions::completed, so the result is the one an uninterrupted run gives.
// Shutdown() stops starting jobs, stops running ones at the next trial boundary, writes their
// trials and leaves them `running` in the store, to be resumed by the next Start().
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "serve/event_log.h"
#include "serve/job_store.h"
#include "serve/metrics.h"
#include "serve/planner.h"
#include "serve/trial_writer.h"

namespace mcb::serve {

struct QueueOptions {
  int workers = 1;               // jobs run at once
  std::size_t max_queue = 64;    // queued (not yet running) jobs; more are refused
  int threads = 0;               // engine threads per job; 0: the spec's, else every core
};

// What a running job reports live (GET /v1/jobs/{id} reads it).
struct LiveProgress {
  std::uint64_t trials_done = 0;   // including trials reused from the store
  std::uint64_t trials_total = 0;
  std::optional<double> eta_s;     // from this run's rate; none before the first trial
  bool cancel_requested = false;
};

class JobQueue {
 public:
  enum class Outcome { kAccepted, kReplayed, kQueueFull, kConflict, kStoreError };
  struct Submitted {
    Outcome outcome;
    std::optional<JobRecord> job;  // set for kAccepted and kReplayed (and kConflict: the other)
    std::string error;             // kStoreError
  };
  enum class CancelOutcome { kCancelled, kStopping, kAlreadyFinished, kNotFound };

  JobQueue(JobStore& store, TrialWriter& writer, EventLog& log, Metrics& metrics,
           Planner& planner, QueueOptions options);
  ~JobQueue();  // Shutdown()
  JobQueue(const JobQueue&) = delete;
  JobQueue& operator=(const JobQueue&) = delete;

  void Start();
  // `job.spec` must already have passed PlanJob. With an idempotency key that names an
  // existing job: kReplayed with that job, or kConflict when its spec differs.
  Submitted Submit(const NewJob& job);
  CancelOutcome Cancel(const std::string& id);
  // Waits until the job is no longer running in this process (or the timeout passes).
  void WaitWhileRunning(const std::string& id, std::chrono::milliseconds timeout);
  std::optional<LiveProgress> Live(const std::string& id);
  std::size_t QueueLength();
  std::size_t RunningCount();
  // Seconds a refused client should wait: the shortest ETA of the running jobs, in [1, 60].
  int RetryAfterSeconds();
  void Shutdown();

 private:
  struct Running {
    std::atomic<std::uint64_t> done{0};
    std::atomic<bool> cancel{false};
    std::atomic<bool> user_cancel{false};
    std::uint64_t total = 0, done_at_start = 0;
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  };
  void WorkerLoop();
  void RunOne(const std::string& id, Running& state);
  void Transition(const JobRecord& job, JobStatus from, JobStatus to,
                  const nlohmann::ordered_json& extra = nlohmann::ordered_json::object());
  static LiveProgress Snapshot(const Running& state);

  JobStore& store_;
  TrialWriter& writer_;
  EventLog& log_;
  Metrics& metrics_;
  Planner& planner_;
  const QueueOptions options_;

  std::mutex mutex_;
  std::condition_variable work_cv_, done_cv_;
  std::deque<std::string> queue_;
  std::map<std::string, std::shared_ptr<Running>> running_;
  bool stop_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace mcb::serve
