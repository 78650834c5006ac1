// Job queue and its runner threads. Each job runs in a worker process (serve/worker_process.h,
// server/cli_worker.cpp); a runner thread starts it, follows its report pipe, signals it on
// cancel, shutdown or timeout, and records the transitions and the result.
#include "serve/job_queue.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include <signal.h>

#include "mcb/runner/monte_carlo.h"
#include "mcb/runner/result_json.h"
#include "serve/store_retry.h"

namespace mcb::serve {

JobQueue::JobQueue(JobStore& store, TrialWriter& writer, EventLog& log, Metrics& metrics,
                   Planner& planner, QueueOptions options)
    : store_(store), writer_(writer), log_(log), metrics_(metrics), planner_(planner),
      options_(options) {}

JobQueue::~JobQueue() { Shutdown(); }

void JobQueue::Start() {
  {
    std::lock_guard lock(mutex_);
    for (const JobRecord& job : store_.Unfinished()) {
      // When the store refuses this, the job stays "running" there until RunOne marks it.
      std::string db_error;
      if (job.status == JobStatus::kRunning && store_.MarkQueued(job.id, &db_error)) {
        Transition(job, JobStatus::kRunning, JobStatus::kQueued,
                   {{"reason", "resumed after restart"}, {"trials_done", job.trials_done}});
      } else if (job.status == JobStatus::kRunning) {
        log_.Write("store_error", {{"id", job.id}, {"write", "mark_queued"}, {"message", db_error}});
      }
      queue_.push_back(job.id);
    }
  }
  for (int i = 0; i < std::max(1, options_.workers); ++i)
    workers_.emplace_back([this] { WorkerLoop(); });
}

JobQueue::Submitted JobQueue::Submit(const NewJob& job) {
  std::lock_guard lock(mutex_);
  if (job.idempotency_key) {
    if (auto existing = store_.FindByIdempotencyKey(*job.idempotency_key)) {
      const Outcome o = existing->spec == job.spec ? Outcome::kReplayed : Outcome::kConflict;
      return {o, existing, ""};
    }
  }
  if (stop_ || queue_.size() >= options_.max_queue) return {Outcome::kQueueFull, std::nullopt, ""};
  bool existed = false;
  std::string error;
  auto record = store_.Insert(job, &existed, &error);
  if (!record) return {Outcome::kStoreError, std::nullopt, error};
  queue_.push_back(record->id);
  log_.Write("job", {{"id", record->id}, {"from", nullptr}, {"to", "queued"},
                     {"trials_total", record->trials_total}});
  work_cv_.notify_one();
  return {Outcome::kAccepted, record, ""};
}

JobQueue::CancelOutcome JobQueue::Cancel(const std::string& id) {
  std::unique_lock lock(mutex_);
  if (auto it = running_.find(id); it != running_.end()) {
    it->second->user_cancel = true;
    it->second->cancel = true;
    return CancelOutcome::kStopping;
  }
  auto job = store_.Get(id);
  if (!job) return CancelOutcome::kNotFound;
  if (IsFinished(job->status)) return CancelOutcome::kAlreadyFinished;
  // Queued (or stored as running by a previous process and not yet picked up). A refused
  // write leaves it queued: the client hears 503 and may ask again.
  std::string db_error;
  if (!store_.Finish(id, JobStatus::kCancelled, NowMs(), std::nullopt, "", "", &db_error)) {
    metrics_.StoreWriteFailed();
    log_.Write("store_error", {{"id", id}, {"write", "cancel"}, {"message", db_error}});
    return CancelOutcome::kStoreError;
  }
  queue_.erase(std::remove(queue_.begin(), queue_.end(), id), queue_.end());
  if (options_.executor) options_.executor->CancelQueued(id);
  Transition(*job, job->status, JobStatus::kCancelled, {{"reason", "cancelled before it ran"}});
  return CancelOutcome::kCancelled;
}

void JobQueue::WaitWhileRunning(const std::string& id, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  done_cv_.wait_for(lock, timeout, [&] { return running_.count(id) == 0; });
}

LiveProgress JobQueue::Snapshot(const Running& state) {
  LiveProgress p;
  p.trials_done = state.done.load();
  p.trials_total = state.total;
  p.cancel_requested = state.user_cancel.load();
  p.worker_pid = state.pid.load();
  {
    std::lock_guard lock(state.store_error_mutex);
    if (!state.store_error.empty()) p.store_error = state.store_error;
  }
  const std::uint64_t fresh = p.trials_done - std::min(p.trials_done, state.done_at_start);
  if (fresh > 0) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - state.start).count();
    const double remaining = static_cast<double>(p.trials_total - std::min(p.trials_total, p.trials_done));
    p.eta_s = remaining * elapsed / static_cast<double>(fresh);
  }
  return p;
}

std::optional<LiveProgress> JobQueue::Live(const std::string& id) {
  std::lock_guard lock(mutex_);
  auto it = running_.find(id);
  if (it == running_.end()) return std::nullopt;
  LiveProgress p = Snapshot(*it->second);
  if (options_.executor) p.executor_detail = options_.executor->Describe(id);
  return p;
}

std::size_t JobQueue::QueueLength() {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

std::size_t JobQueue::RunningCount() {
  std::lock_guard lock(mutex_);
  return running_.size();
}

int JobQueue::RetryAfterSeconds() {
  std::lock_guard lock(mutex_);
  // The shortest ETA of the running jobs; before any has one, how long recent runs took
  // (jobs of 50 ms must not make clients wait a minute); with neither, 1 s.
  std::optional<double> best;
  for (const auto& [id, state] : running_)
    if (auto eta = Snapshot(*state).eta_s) best = std::min(best.value_or(*eta), *eta);
  if (!best) best = recent_run_s_ > 0.0 ? recent_run_s_ : 1.0;
  return static_cast<int>(std::clamp(std::ceil(*best), 1.0, 60.0));
}

void JobQueue::Shutdown() {
  {
    std::lock_guard lock(mutex_);
    if (stop_ && workers_.empty()) return;
    stop_ = true;
    for (auto& [id, state] : running_) state->cancel = true;  // not user_cancel: a checkpoint
  }
  work_cv_.notify_all();
  for (std::thread& t : workers_) t.join();
  workers_.clear();
  writer_.Flush();
}

void JobQueue::Transition(const JobRecord& job, JobStatus from, JobStatus to,
                          const nlohmann::ordered_json& extra) {
  nlohmann::ordered_json fields = {{"id", job.id}, {"from", StatusName(from)}, {"to", StatusName(to)}};
  for (const auto& [k, v] : extra.items()) fields[k] = v;
  log_.Write("job", fields);
}

void JobQueue::WorkerLoop() {
  while (true) {
    std::string id;
    std::shared_ptr<Running> state;
    {
      std::unique_lock lock(mutex_);
      work_cv_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      id = queue_.front();
      queue_.pop_front();
      state = std::make_shared<Running>();
      running_[id] = state;
    }
    try {
      RunOne(id, *state);
    } catch (const std::exception& e) {
      // RunOne handles the engine's failures; this is the store or memory failing.
      log_.Write("worker_error", {{"id", id}, {"message", e.what()}});
    }
    {
      std::lock_guard lock(mutex_);
      running_.erase(id);
      const double took =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - state->start).count();
      recent_run_s_ = recent_run_s_ > 0.0 ? 0.7 * recent_run_s_ + 0.3 * took : took;
    }
    done_cv_.notify_all();
  }
}

std::optional<std::pair<std::string, std::string>> JobQueue::PartialResult(const JobRecord& job) {
  auto plan = planner_.Plan(job.spec);
  if (!plan.ok()) return std::nullopt;
  std::map<std::pair<std::size_t, std::uint64_t>, TrialOutcome> completed;
  for (const auto& [key, text] : store_.LoadTrials(job.id)) {
    auto outcome = TrialOutcomeFromJson(text);
    if (!outcome.ok() || key.first < 0 || key.second < 0 ||
        static_cast<std::size_t>(key.first) >= plan->points.size() || key.second >= plan->trials)
      continue;
    completed.emplace(std::pair{static_cast<std::size_t>(key.first),
                                static_cast<std::uint64_t>(key.second)},
                      std::move(*outcome));
  }
  if (completed.empty()) return std::nullopt;
  const std::atomic<bool> stop{true};  // every trial not stored is skipped: nothing runs here
  RunOptions run;
  run.threads = 1;
  run.cancel = &stop;
  run.completed = &completed;
  JobResult result = RunJob(*plan, run);
  return std::pair{ResultToJson(result), TrialsToCsv(result)};
}

void JobQueue::Supervise(WorkerProcess& worker, JobRecord& job, Running& state,
                         bool* timed_out) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point started = Clock::now();
  std::optional<Clock::time_point> kill_at;
  bool announced = false;
  std::uint64_t counted = 0;  // trials of this run already added to the metrics
  while (worker.Poll(std::chrono::milliseconds(50))) {
    const WorkerReport& r = worker.report();
    if (r.started && !announced) {
      announced = true;
      {
        std::lock_guard lock(mutex_);  // Live() reads these under it
        state.total = r.trials_total;
        state.done_at_start = r.trials_reused;
        state.start = Clock::now();
      }
      counted = r.trials_reused;
      Transition(job, job.status, JobStatus::kRunning,
                 {{"trials_reused", r.trials_reused}, {"trials_total", r.trials_total},
                  {"worker_pid", worker.pid()}});
      job.status = JobStatus::kRunning;
    }
    if (r.trials_done > counted) {
      metrics_.AddTrials(r.trials_done - counted);
      counted = r.trials_done;
    }
    state.done = r.trials_done;
    const Clock::time_point now = Clock::now();
    if (state.cancel && !kill_at) {
      worker.Signal(SIGTERM);
      kill_at = now + (state.user_cancel ? kCancelGrace : kShutdownGrace);
    }
    if (options_.job_timeout.count() > 0 && !*timed_out && now - started > options_.job_timeout) {
      *timed_out = true;
      worker.Signal(SIGKILL);
    }
    if (kill_at && now > *kill_at) {
      worker.Signal(SIGKILL);
      kill_at = now + std::chrono::hours(1);
    }
  }
}

bool JobQueue::StoreWrite(const std::string& id, Running& state, const std::string& what,
                          const std::function<bool(std::string*)>& write) {
  return RetryStoreWrite(
      store_, log_, metrics_, id, what, write,
      [this] {
        std::lock_guard lock(mutex_);
        return stop_;
      },
      [&state](const std::string& error) {
        std::lock_guard lock(state.store_error_mutex);
        state.store_error = error;
      });
}

void JobQueue::RunOne(const std::string& id, Running& state) {
  auto job = store_.Get(id);
  if (!job || IsFinished(job->status)) return;
  if (options_.executor) return RunWithExecutor(std::move(*job), state);
  auto finish = [&](JobStatus to, const std::optional<std::string>& error,
                    std::optional<std::pair<std::string, std::string>> result) {
    if (!result) result = std::pair{std::string(), std::string()};
    const std::int64_t now_ms = NowMs();
    if (!StoreWrite(id, state, "finish", [&](std::string* db_error) {
          return store_.Finish(id, to, now_ms, error, result->first, result->second, db_error);
        })) {
      // Shut down before the store took it: the job stays running there and resumes.
      log_.Write("job", {{"id", id}, {"checkpoint", true}, {"trials_done", state.done.load()}});
      return;
    }
    nlohmann::ordered_json extra = {{"trials_done", state.done.load()}};
    if (error) extra["error"] = *error;
    Transition(*job, job->status, to, extra);
  };

  WorkerLaunch command = options_.worker;
  command.job_id = id;
  command.threads = options_.threads;
  std::string error;
  const std::int64_t started_ms = NowMs();
  if (!StoreWrite(id, state, "mark_running", [&](std::string* db_error) {
        return store_.MarkRunning(id, started_ms, db_error);  // a crash from here: resumed
      }))
    return;
  auto worker = WorkerProcess::Start(command, &error);
  if (!worker) return finish(JobStatus::kFailed, error, std::nullopt);
  state.pid = worker->pid();
  bool timed_out = false;
  Supervise(*worker, *job, state, &timed_out);
  const WorkerExit exit = worker->Wait();
  state.pid = 0;
  WorkerReport report = worker->report();

  const auto stored = store_.Get(id);
  const std::uint64_t kept =
      stored ? static_cast<std::uint64_t>(std::max<std::int64_t>(0, stored->trials_done)) : 0;
  state.done = std::max<std::uint64_t>(kept, report.started ? report.trials_reused : 0);
  const std::string total = report.started ? std::to_string(report.trials_total)
                                           : std::to_string(job->trials_total);
  const std::string after =
      " after " + std::to_string(state.done.load()) + " of " + total + " trials";

  const bool reported = !exit.signaled && exit.code == 0 && report.result_json && report.trials_csv;
  const nlohmann::json doc =
      reported ? nlohmann::json::parse(*report.result_json, nullptr, false) : nlohmann::json();
  const bool complete = reported && doc.is_object() && !doc.value("cancelled", false);
  if (complete) {  // whatever was asked meanwhile, the job has its whole result
    return finish(JobStatus::kSucceeded, std::nullopt,
                  std::pair{std::move(*report.result_json), std::move(*report.trials_csv)});
  }
  if (state.cancel && !state.user_cancel) {  // shutdown: keep it running, resume next start
    log_.Write("job", {{"id", id}, {"checkpoint", true}, {"trials_done", state.done.load()}});
    return;
  }
  if (state.user_cancel) {
    std::optional<std::pair<std::string, std::string>> result;
    if (reported)
      result = std::pair{*report.result_json, *report.trials_csv};
    else
      result = PartialResult(*job);  // stopped by SIGKILL: the stored trials
    return finish(JobStatus::kCancelled, std::nullopt, std::move(result));
  }
  if (timed_out) {
    return finish(JobStatus::kFailed,
                  "the job exceeded the service's job timeout (--job-timeout " +
                      std::to_string(options_.job_timeout.count()) + " s) and its worker was killed" +
                      after,
                  std::nullopt);
  }
  if (exit.signaled) {
    std::string message = "worker process killed by signal " + std::to_string(exit.code) + " (" +
                          SignalName(exit.code) + ")" + after;
    if (options_.worker.memory_limit_bytes > 0)
      message += " (the job memory limit is " + std::to_string(options_.worker.memory_limit_bytes) +
                 " bytes; the job may have exceeded it)";
    return finish(JobStatus::kFailed, message, std::nullopt);
  }
  if (!reported) {
    std::string message = report.error ? *report.error
                                       : "worker process exited with status " +
                                             std::to_string(exit.code) + " without a result";
    return finish(JobStatus::kFailed, message + after, std::nullopt);
  }
  // A partial result nobody here asked for (the worker got SIGTERM from elsewhere).
  finish(JobStatus::kCancelled, std::nullopt,
         std::pair{std::move(*report.result_json), std::move(*report.trials_csv)});
}

void JobQueue::RunWithExecutor(JobRecord job, Running& state) {
  {
    std::lock_guard lock(mutex_);  // Live() reads these under it
    state.total = static_cast<std::uint64_t>(std::max<std::int64_t>(0, job.trials_total));
    state.done = static_cast<std::uint64_t>(std::max<std::int64_t>(0, job.trials_done));
    state.done_at_start = state.done;
  }
  const std::int64_t started_ms = NowMs();
  if (!StoreWrite(job.id, state, "mark_running", [&](std::string* db_error) {
        return store_.MarkRunning(job.id, started_ms, db_error);
      }))
    return;
  Transition(job, job.status, JobStatus::kRunning, {{"executor", options_.executor->name()}});
  const JobStatus from = JobStatus::kRunning;
  ExecutionControl control{state.cancel, state.user_cancel, state.done};
  ExecutionOutcome o = options_.executor->Run(job, control);
  if (o.kind == ExecutionOutcome::Kind::kCheckpoint) {
    log_.Write("job", {{"id", job.id}, {"checkpoint", true}, {"trials_done", state.done.load()}});
    return;
  }
  const JobStatus to = o.kind == ExecutionOutcome::Kind::kSucceeded ? JobStatus::kSucceeded
                       : o.kind == ExecutionOutcome::Kind::kCancelled ? JobStatus::kCancelled
                                                                      : JobStatus::kFailed;
  if (o.kind == ExecutionOutcome::Kind::kSucceeded) metrics_.AddTrials(state.total - std::min(state.total, state.done_at_start));
  if (!o.result) o.result = std::pair{std::string(), std::string()};
  const std::int64_t now_ms = NowMs();
  if (!StoreWrite(job.id, state, "finish", [&](std::string* db_error) {
        return store_.Finish(job.id, to, now_ms, o.error, o.result->first, o.result->second, db_error);
      })) {
    log_.Write("job", {{"id", job.id}, {"checkpoint", true}, {"trials_done", state.done.load()}});
    return;
  }
  nlohmann::ordered_json extra = {{"trials_done", state.done.load()}, {"executor", options_.executor->name()}};
  if (o.error) extra["error"] = *o.error;
  Transition(job, from, to, extra);
}

}  // namespace mcb::serve
