#pragma once
// The slurm executor of `mcbench serve --executor slurm`: a job is split into shards and run
// as one Slurm job array (slurm/shard_scripts.h: task K runs `mcbench run spec.json --shard
// K/N`), followed with sacct/scontrol and the shard files (slurm/shard_tracker.h), a failed
// task resubmitted (that index only) up to `max_attempts` runs, and the shards merged here
// into the job's result, which the queue stores. Every array id goes into the store
// (slurm_store.h) as soon as sbatch returns it, so a restarted service follows the same
// arrays rather than submitting again. Cancel runs scancel on the job's arrays; a shutdown
// leaves them running (kCheckpoint).
//
// The work directory (default: `slurm/` beside the database), the data root and the mcbench
// binary must be at the same paths on every node (a shared filesystem).
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "serve/event_log.h"
#include "serve/executor.h"
#include "serve/planner.h"
#include "serve/slurm_store.h"
#include "slurm/shard_scripts.h"

namespace mcb::serve {

struct SlurmExecutorOptions {
  int shards = 0;                          // shards per job; 0: from trials_per_shard
  std::int64_t trials_per_shard = 10'000;  // (all points) when shards == 0
  std::string work_dir;                    // one directory per job under it
  int max_attempts = 3;                    // runs of one shard, the first included
  std::chrono::milliseconds poll{2000};
  slurm::ShardScriptOptions script;        // binary, data root, plugins, partition, ...
};

class SlurmExecutor final : public Executor {
 public:
  SlurmExecutor(SlurmExecutorOptions options, std::unique_ptr<SlurmStore> store, Planner& planner,
                EventLog& log)
      : options_(std::move(options)), store_(std::move(store)), planner_(planner), log_(log) {}
  const char* name() const override { return "slurm"; }
  ExecutionOutcome Run(const JobRecord& job, ExecutionControl& control) override;
  nlohmann::ordered_json Describe(const std::string& job_id) override;
  void CancelQueued(const std::string& job_id) override;  // scancel of its stored arrays

  // Shards for a job of `points` x `trials`: options.shards, or the total over
  // trials_per_shard rounded up; within [1, trials] (each shard needs a trial per point).
  static int ShardCount(const SlurmExecutorOptions& options, std::int64_t trials, std::size_t points);

 private:
  void Publish(const std::string& job_id, nlohmann::ordered_json status);
  ExecutionOutcome Merge(const slurm::ShardLayout& layout);

  const SlurmExecutorOptions options_;
  std::unique_ptr<SlurmStore> store_;
  Planner& planner_;
  EventLog& log_;
  std::mutex mutex_;
  std::map<std::string, nlohmann::ordered_json> live_;  // job id -> shard status
};

}  // namespace mcb::serve
