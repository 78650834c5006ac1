#pragma once
// Follows the shards of one job on Slurm: which array (or resubmission) runs each shard, the
// state Slurm gives its task, and whether its result file is there. A shard is done when its
// result file exists (tasks write it atomically as their last act); it has failed when its
// task is no longer pending or running and the file is missing (failed, cancelled with
// scancel, killed for its time limit, or gone from Slurm's memory). Resubmit() runs a failed
// shard again as a one-task array of that index only, up to `max_attempts` runs in all.
//
// Not thread-safe; one thread owns a tracker.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "slurm/shard_scripts.h"
#include "slurm/slurm_client.h"

namespace mcb::slurm {

// One sbatch of the shard script: the array's job id and the task indices it ran.
struct ArraySubmission {
  std::string array_id;
  std::vector<int> indices;
};

struct ShardStatus {
  int index = 0;
  std::string slurm_id;  // "12_3": the array job id and task index of its latest run
  TaskState state = TaskState::kPending;
  int attempts = 0;      // runs submitted so far
  bool done = false;     // its result file exists
  int gone_polls = 0;    // polls in a row that Slurm did not know its task
  // Gone counts only when seen twice, so one failed query does not resubmit everything.
  bool failed() const {
    return !done && !IsActive(state) && (state != TaskState::kGone || gone_polls >= 2);
  }
};

class ShardTracker {
 public:
  ShardTracker(ShardLayout layout, SlurmClient client, int max_attempts)
      : layout_(std::move(layout)), client_(client), max_attempts_(max_attempts) {}

  // Records a submission (made here by Submit/Resubmit, or found in a store after a restart).
  void Add(const ArraySubmission& submission);
  // Submits the shard script for every shard; the submission, or nullopt with *error.
  std::optional<ArraySubmission> SubmitAll(std::string* error);
  // Submits shard `index` again (attempts must be < max_attempts).
  std::optional<ArraySubmission> Resubmit(int index, std::string* error);
  // Asks Slurm, then looks for the result files (in that order, so a task that ends in
  // between is seen done rather than failed). Returns every shard's status.
  const std::vector<ShardStatus>& Poll();
  const std::vector<ShardStatus>& shards() const { return shards_; }
  bool AllDone() const;
  int max_attempts() const { return max_attempts_; }
  // Array ids whose tasks may still be pending or running.
  std::vector<std::string> ActiveArrays() const;
  std::vector<std::string> AllArrays() const;
  const ShardLayout& layout() const { return layout_; }

 private:
  ShardLayout layout_;
  SlurmClient client_;
  int max_attempts_;
  std::vector<ArraySubmission> submissions_;
  std::vector<ShardStatus> shards_ = std::vector<ShardStatus>(static_cast<std::size_t>(layout_.shard_count()));
};

}  // namespace mcb::slurm
