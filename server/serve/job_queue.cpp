// Job queue and workers. The engine does the parallel work (RunJob, oneTBB); a worker only
// plans, feeds RunJob the stored trials and records transitions.
#include "serve/job_queue.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include "mcb/runner/monte_carlo.h"
#include "mcb/runner/result_json.h"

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
      if (job.status == JobStatus::kRunning) {
        store_.MarkQueued(job.id);
        Transition(job, JobStatus::kRunning, JobStatus::kQueued,
                   {{"reason", "resumed after restart"}, {"trials_done", job.trials_done}});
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
  // Queued (or stored as running by a previous process and not yet picked up).
  queue_.erase(std::remove(queue_.begin(), queue_.end(), id), queue_.end());
  store_.Finish(id, JobStatus::kCancelled, NowMs(), std::nullopt, "", "");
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
  return Snapshot(*it->second);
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
  double best = 60.0;
  for (const auto& [id, state] : running_)
    if (auto eta = Snapshot(*state).eta_s) best = std::min(best, *eta);
  return static_cast<int>(std::clamp(std::ceil(best), 1.0, 60.0));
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
    }
    done_cv_.notify_all();
  }
}

void JobQueue::RunOne(const std::string& id, Running& state) {
  auto job = store_.Get(id);
  if (!job || IsFinished(job->status)) return;
  auto fail = [&](const std::string& message) {
    writer_.Flush();
    store_.Finish(id, JobStatus::kFailed, NowMs(), message, "", "");
    Transition(*job, job->status, JobStatus::kFailed, {{"error", message}});
  };
  auto plan = planner_.Plan(job->spec);
  if (!plan.ok()) return fail("the stored spec no longer plans: " + Describe(plan.error()));

  std::map<std::pair<std::size_t, std::uint64_t>, TrialOutcome> completed;
  for (const auto& [key, text] : store_.LoadTrials(id)) {
    auto outcome = TrialOutcomeFromJson(text);
    if (!outcome.ok() || key.first < 0 || key.second < 0 ||
        static_cast<std::size_t>(key.first) >= plan->points.size() || key.second >= plan->trials)
      continue;  // unreadable or foreign: the trial is simply run again
    completed.emplace(std::pair{static_cast<std::size_t>(key.first),
                                static_cast<std::uint64_t>(key.second)},
                      std::move(*outcome));
  }
  state.total = static_cast<std::uint64_t>(plan->trials) * plan->points.size();
  state.done_at_start = completed.size();
  state.start = std::chrono::steady_clock::now();
  store_.MarkRunning(id, NowMs());
  Transition(*job, job->status, JobStatus::kRunning,
             {{"trials_reused", completed.size()}, {"trials_total", state.total}});
  job->status = JobStatus::kRunning;

  RunOptions run;
  run.threads = options_.threads;
  run.trials_done = &state.done;
  run.cancel = &state.cancel;
  run.completed = &completed;
  run.on_trial = [&](std::size_t point, std::uint64_t trial, const TrialOutcome& outcome) {
    writer_.Add(TrialRow{id, static_cast<std::int64_t>(point), static_cast<std::int64_t>(trial),
                         TrialOutcomeToJson(outcome)});
    metrics_.AddTrials(1);
  };
  JobResult result;
  try {
    result = RunJob(*plan, run);
  } catch (const std::exception& e) {
    return fail(std::string("the engine failed: ") + e.what());
  }
  writer_.Flush();
  if (state.cancel && !state.user_cancel) {  // shutdown: keep it running, resume next start
    log_.Write("job", {{"id", id}, {"checkpoint", true}, {"trials_done", state.done.load()}});
    return;
  }
  const JobStatus to = result.cancelled ? JobStatus::kCancelled : JobStatus::kSucceeded;
  store_.Finish(id, to, NowMs(), std::nullopt, ResultToJson(result), TrialsToCsv(result));
  Transition(*job, JobStatus::kRunning, to, {{"trials_done", state.done.load()}});
}

}  // namespace mcb::serve
