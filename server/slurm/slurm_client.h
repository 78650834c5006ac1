#pragma once
// The few Slurm commands mcbench uses, run as programs (sbatch, scancel, sacct, scontrol):
// submit a batch script (optionally as an array of chosen indices, with a dependency), cancel
// jobs, and read the state of every task of an array.
//
// Task states come from `sacct` when the cluster keeps accounting (slurmdbd); otherwise from
// `scontrol show job` (which knows a finished job until MinJobAge passes). A task neither
// reports is kGone: finished long ago or never known; the caller decides from its own files
// (a shard's result file) whether it succeeded.
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mcb::slurm {

enum class TaskState { kPending, kRunning, kCompleted, kFailed, kCancelled, kGone };
const char* TaskStateName(TaskState s);  // "pending", "running", ...
// Slurm's state word ("RUNNING", "CANCELLED+", "OUT_OF_MEMORY", ...) in these terms.
TaskState TaskStateFromSlurm(const std::string& word);
inline bool IsActive(TaskState s) { return s == TaskState::kPending || s == TaskState::kRunning; }

// "0-3,5,7-8%2" -> {0,1,2,3,5,7,8}; nullopt when it is not such a list.
std::optional<std::vector<int>> ParseIndexList(const std::string& text);
// {0,1,2,5} -> "0-2,5".
std::string FormatIndexList(const std::vector<int>& indices);

// Parses `scontrol show job ID -o` (one record per line) into index -> state, for the
// records whose ArrayJobId is `array_id`.
std::map<int, TaskState> ParseScontrolTasks(const std::string& text, const std::string& array_id);
// Parses `sacct -X -n -P -o JobID,State` lines ("12_0|COMPLETED", "12_[1-3]|PENDING").
std::map<int, TaskState> ParseSacctTasks(const std::string& text, const std::string& array_id);

struct Submission {
  std::string script_path;
  std::optional<std::vector<int>> array;  // --array=LIST on the command line (overrides the script's)
  std::string dependency;                 // --dependency=..., "" for none
};

class SlurmClient {
 public:
  // Runs `sbatch --parsable ...`; the job id, or nullopt with *error holding sbatch's message.
  std::optional<std::string> Submit(const Submission& submission, std::string* error) const;
  // `scancel ID...`; false with *error on failure (cancelling a finished job is no failure).
  bool Cancel(const std::vector<std::string>& job_ids, std::string* error) const;
  // The state of each task of array `array_id` that Slurm still knows.
  std::map<int, TaskState> Tasks(const std::string& array_id) const;
  // The state of a plain (non-array) job, kGone when Slurm no longer knows it.
  TaskState JobState(const std::string& job_id) const;
};

}  // namespace mcb::slurm
