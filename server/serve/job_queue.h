#pragma once
// The bounded job queue and its runners. Submit() stores the job (status queued) before it
// returns, so an accepted job survives any crash; `workers` threads take jobs in submission
// order and run each in its own worker process (`mcbench worker`, worker_process.h): the worker
// plans the stored spec, runs it with RunJob on `threads` engine threads (0: every core),
// writes its trials to the store (TrialWriter) and reports progress and the result through a
// pipe. This process keeps the job's transitions and stores the result. A worker that crashes
// (signal), exits with an error, runs longer than `job_timeout` or out of `memory_limit` fails
// its job; the service goes on.
//
// Resume: Start() re-queues every queued or running job found in the store, oldest first; the
// worker re-plans it from its stored spec and passes its stored trials to RunJob as
// RunOptions::completed, so the result is the one an uninterrupted run gives.
// Cancel() sends the worker SIGTERM (it stops at the next trial boundary and reports a partial
// result), then SIGKILL after kCancelGrace. Shutdown() does the same without cancelling: the
// trials written so far stay and the job stays `running` in the store, resumed by the next
// Start().
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "serve/event_log.h"
#include "serve/executor.h"
#include "serve/job_store.h"
#include "serve/metrics.h"
#include "serve/planner.h"
#include "serve/trial_writer.h"
#include "serve/worker_process.h"

namespace mcb::serve {

struct QueueOptions {
  int workers = 1;               // jobs run at once
  std::size_t max_queue = 64;    // queued (not yet running) jobs; more are refused
  int threads = 0;               // engine threads per job; 0: the spec's, else every core
  // The worker command line (executable, database, data root, forwarded extra arguments,
  // memory limit); job_id and threads are filled in per job.
  WorkerLaunch worker;
  std::chrono::seconds job_timeout{0};  // per run of a job; 0: none
  // Runs the jobs instead of local worker processes (e.g. on Slurm); null: the local ones.
  std::shared_ptr<Executor> executor;
};

// SIGTERM to SIGKILL: for a cancel, and for a shutdown (which lets the worker write its trials).
inline constexpr std::chrono::milliseconds kCancelGrace{600};
inline constexpr std::chrono::milliseconds kShutdownGrace{3000};

// What a running job reports live (GET /v1/jobs/{id} reads it).
struct LiveProgress {
  std::uint64_t trials_done = 0;   // including trials reused from the store
  std::uint64_t trials_total = 0;
  std::optional<double> eta_s;     // from this run's rate; none before the first trial
  bool cancel_requested = false;
  std::int64_t worker_pid = 0;     // the job's worker process; 0 before it starts
  std::optional<std::string> store_error;  // a transition the store refused, being retried
  nlohmann::ordered_json executor_detail;  // Executor::Describe (null for the local executor)
};

class JobQueue {
 public:
  enum class Outcome { kAccepted, kReplayed, kQueueFull, kConflict, kStoreError };
  struct Submitted {
    Outcome outcome;
    std::optional<JobRecord> job;  // set for kAccepted and kReplayed (and kConflict: the other)
    std::string error;             // kStoreError
  };
  enum class CancelOutcome { kCancelled, kStopping, kAlreadyFinished, kNotFound, kStoreError };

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
  // Seconds a refused client should wait, in [1, 60]: the shortest ETA of the running jobs,
  // else the recent runs' duration, else 1.
  int RetryAfterSeconds();
  void Shutdown();

 private:
  struct Running {
    std::atomic<std::uint64_t> done{0};
    std::atomic<bool> cancel{false};
    std::atomic<bool> user_cancel{false};
    std::atomic<std::int64_t> pid{0};
    std::uint64_t total = 0, done_at_start = 0;
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    mutable std::mutex store_error_mutex;
    std::string store_error;  // "" when the store took every write
  };
  // A transition of a job being run here, retried until the store holds it (store_retry.h);
  // false only when a shutdown came first.
  bool StoreWrite(const std::string& id, Running& state, const std::string& what,
                  const std::function<bool(std::string*)>& write);
  void WorkerLoop();
  void RunOne(const std::string& id, Running& state);
  // RunOne for QueueOptions::executor.
  void RunWithExecutor(JobRecord job, Running& state);
  // Follows the worker until it exits: progress, cancel/shutdown signals, the timeout.
  void Supervise(WorkerProcess& worker, JobRecord& job, Running& state, bool* timed_out);
  // A result of the trials stored so far (no trial runs), for a job stopped without one.
  std::optional<std::pair<std::string, std::string>> PartialResult(const JobRecord& job);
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
  double recent_run_s_ = 0.0;  // smoothed duration of the runs finished here (Retry-After)
  std::vector<std::thread> workers_;
};

}  // namespace mcb::serve
