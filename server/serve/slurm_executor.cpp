#include "serve/slurm_executor.h"

#include <algorithm>
#include <fstream>
#include <system_error>
#include <thread>

#include "mcb/core/file_read.h"
#include "mcb/runner/result_json.h"
#include "slurm/shard_set.h"
#include "slurm/shard_tracker.h"

namespace mcb::serve {
namespace {

namespace fs = std::filesystem;

std::uint64_t ShardTrials(std::uint64_t trials, std::uint64_t points, int n, int k) {
  const auto nn = static_cast<std::uint64_t>(n), kk = static_cast<std::uint64_t>(k);
  return points * (trials > kk ? (trials - kk + nn - 1) / nn : 0);
}

bool WriteText(const fs::path& path, const std::string& text, std::string* error) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out.flush()) {
      *error = "cannot write " + path.string();
      return false;
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) *error = "cannot write " + path.string() + ": " + ec.message();
  return !ec;
}

ExecutionOutcome Failed(std::string message) {
  ExecutionOutcome o;
  o.kind = ExecutionOutcome::Kind::kFailed;
  o.error = std::move(message);
  return o;
}

}  // namespace

int SlurmExecutor::ShardCount(const SlurmExecutorOptions& o, std::int64_t trials, std::size_t points) {
  std::int64_t n = o.shards;
  if (n <= 0) {
    const std::int64_t total = trials * static_cast<std::int64_t>(points);
    const std::int64_t per = std::max<std::int64_t>(1, o.trials_per_shard);
    n = (total + per - 1) / per;
  }
  return static_cast<int>(std::clamp<std::int64_t>(n, 1, std::min<std::int64_t>(std::max<std::int64_t>(trials, 1), 1000)));
}

void SlurmExecutor::Publish(const std::string& job_id, nlohmann::ordered_json status) {
  std::lock_guard lock(mutex_);
  if (status.is_null())
    live_.erase(job_id);
  else
    live_[job_id] = std::move(status);
}

nlohmann::ordered_json SlurmExecutor::Describe(const std::string& job_id) {
  std::lock_guard lock(mutex_);
  auto it = live_.find(job_id);
  return it == live_.end() ? nlohmann::ordered_json() : it->second;
}

void SlurmExecutor::CancelQueued(const std::string& job_id) {
  std::vector<std::string> ids;
  for (const StoredArray& a : store_->Arrays(job_id)) ids.push_back(a.submission.array_id);
  std::string error;
  if (!ids.empty() && !slurm::SlurmClient().Cancel(ids, &error))
    log_.Write("slurm_cancel_error", {{"id", job_id}, {"message", error}});
}

ExecutionOutcome SlurmExecutor::Merge(const slurm::ShardLayout& layout) {
  std::vector<JobResult> shards;
  std::vector<std::string> names;
  for (int k = 0; k < layout.shard_count(); ++k) {
    const fs::path path = layout.shard_result(k);
    auto text = ReadFileBytes(path, path.string());
    if (!text) return Failed("shard " + std::to_string(k) + ": " + ::mcb::Describe(text.error()));
    auto r = ResultFromJson(*text, path.string());
    if (!r.ok()) return Failed("shard " + std::to_string(k) + ": " + ::mcb::Describe(r.error()));
    shards.push_back(std::move(*r));
    names.push_back(path.string());
  }
  if (auto problem = slurm::CheckShardSet(shards, names)) return Failed("merging the shards: " + *problem);
  auto merged = MergeShards(std::move(shards));
  if (!merged.ok()) return Failed("merging the shards: " + ::mcb::Describe(merged.error()));
  ExecutionOutcome o;
  o.kind = ExecutionOutcome::Kind::kSucceeded;
  o.result = std::pair{ResultToJson(*merged), TrialsToCsv(*merged)};
  return o;
}

ExecutionOutcome SlurmExecutor::Run(const JobRecord& job, ExecutionControl& control) {
  auto plan = planner_.Plan(job.spec);
  if (!plan.ok()) return Failed(::mcb::Describe(plan.error()));
  store_->SetExecutor(job.id, name());
  const std::vector<StoredArray> stored = store_->Arrays(job.id);
  const int n = stored.empty() ? ShardCount(options_, plan->trials, plan->points.size())
                               : stored.front().shard_count;
  const fs::path work = stored.empty() ? fs::path(options_.work_dir) / job.id : fs::path(stored.front().work_dir);
  slurm::ShardLayout layout(work, n);
  slurm::ShardScriptOptions script = options_.script;
  script.job_name = "mcbench-" + job.id;
  slurm::SlurmClient client;
  slurm::ShardTracker tracker(layout, client, options_.max_attempts);
  std::string error;
  auto record = [&](const slurm::ArraySubmission& sub) {
    const bool ok = store_->AddArray(job.id, {sub, n, work.string()}, NowMs(), &error);
    log_.Write("slurm_array", {{"id", job.id}, {"array_id", sub.array_id},
                               {"indices", slurm::FormatIndexList(sub.indices)}, {"shards", n}});
    return ok;
  };
  if (stored.empty()) {
    if (!slurm::MakeLayoutDirs(layout, &error)) return Failed(error);
    std::error_code ec;
    for (int k = 0; k < n; ++k) fs::remove(layout.shard_result(k), ec);
    if (!WriteText(layout.spec(), job.spec, &error) ||
        !WriteText(layout.shard_script(), slurm::ShardArrayScript(layout, script), &error))
      return Failed(error);
    auto sub = tracker.SubmitAll(&error);
    if (!sub) return Failed("submitting the job array: " + error);
    if (!record(*sub)) {
      std::string ignored;
      client.Cancel({sub->array_id}, &ignored);
      return Failed(error);
    }
  } else {
    for (const StoredArray& a : stored) tracker.Add(a.submission);
    log_.Write("slurm_resume", {{"id", job.id}, {"arrays", tracker.AllArrays()}});
  }

  const auto trials = static_cast<std::uint64_t>(plan->trials);
  const std::uint64_t points = plan->points.size();
  std::uint64_t last_done = ~std::uint64_t{0};
  while (true) {
    if (control.cancel) {
      if (!control.user_cancel) {  // shutdown: the arrays go on; the next start follows them
        Publish(job.id, nullptr);
        ExecutionOutcome o;
        o.kind = ExecutionOutcome::Kind::kCheckpoint;
        return o;
      }
      std::string ignored;
      client.Cancel(tracker.AllArrays(), &ignored);
      Publish(job.id, nullptr);
      ExecutionOutcome o;
      o.kind = ExecutionOutcome::Kind::kCancelled;
      return o;
    }
    const std::vector<slurm::ShardStatus> shards = tracker.Poll();  // a copy: Resubmit changes the tracker
    std::uint64_t done = 0;
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const auto& s : shards) {
      const std::uint64_t t = ShardTrials(trials, points, n, s.index);
      if (s.done) done += t;
      list.push_back({{"index", s.index}, {"slurm_job", s.slurm_id},
                      {"state", s.done ? "completed" : slurm::TaskStateName(s.state)},
                      {"attempts", s.attempts}, {"trials", t}});
    }
    control.trials_done = done;
    if (done != last_done) {
      store_->SetTrialsDone(job.id, static_cast<std::int64_t>(done));
      last_done = done;
    }
    Publish(job.id, {{"shard_count", n}, {"work_dir", work.string()}, {"arrays", tracker.AllArrays()},
                     {"max_attempts", options_.max_attempts}, {"shards", list}});
    for (const auto& s : shards) {
      if (!s.failed()) continue;
      const std::string array_id = s.slurm_id.substr(0, s.slurm_id.find('_'));
      if (s.attempts >= options_.max_attempts) {
        std::string ignored;
        client.Cancel(tracker.ActiveArrays(), &ignored);
        Publish(job.id, nullptr);
        return Failed("shard " + std::to_string(s.index) + " of " + std::to_string(n) + " (Slurm job " +
                      s.slurm_id + ") " + slurm::TaskStateName(s.state) + " without a result after " +
                      std::to_string(s.attempts) + " attempts; log: " +
                      layout.shard_log(s.index, array_id).string());
      }
      log_.Write("slurm_task_failed", {{"id", job.id}, {"shard", s.index}, {"slurm_job", s.slurm_id},
                                       {"state", slurm::TaskStateName(s.state)}, {"attempt", s.attempts}});
      auto sub = tracker.Resubmit(s.index, &error);
      if (!sub || !record(*sub)) {
        Publish(job.id, nullptr);
        return Failed("resubmitting shard " + std::to_string(s.index) + ": " + error);
      }
    }
    if (tracker.AllDone()) {
      Publish(job.id, nullptr);
      return Merge(layout);
    }
    for (auto waited = std::chrono::milliseconds(0); waited < options_.poll && !control.cancel;
         waited += std::chrono::milliseconds(50))
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace mcb::serve
