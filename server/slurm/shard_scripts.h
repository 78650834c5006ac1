#pragma once
// The sbatch scripts of a sharded job and where its files live. One work directory per job,
// on a filesystem every node sees:
//   WORK/spec.json            the spec the shards run (a copy: later edits do not leak in)
//   WORK/shards.sbatch        the job array: task K runs `mcbench run spec.json --shard K/N`
//                             with N written into the script (never SLURM_ARRAY_TASK_COUNT,
//                             which is 1 when a single failed task is resubmitted)
//   WORK/merge.sbatch         `mcbench merge` of every shard file into the result (CLI only)
//   WORK/shards/shard-K.json  shard K's result, written atomically when the task succeeds
//   WORK/logs/                the tasks' stdout/stderr (shard-K.JOBID.out, merge.JOBID.out)
#include <filesystem>
#include <string>
#include <vector>

namespace mcb::slurm {

struct ShardScriptOptions {
  std::string mcbench;                   // absolute path of the mcbench binary (on every node)
  std::string data_root;                 // absolute; passed to every task as --data
  std::vector<std::string> plugin_dirs;  // passed as --plugin-dir
  std::string job_name = "mcbench";
  std::string partition;                 // "" : the cluster's default
  std::string time_limit;                // --time, "" : the partition's default
  int cpus_per_task = 1;                 // also the engine threads of each task
  std::vector<std::string> sbatch_args;  // extra "#SBATCH ARG" lines, as given
};

class ShardLayout {
 public:
  ShardLayout(std::filesystem::path work_dir, int shard_count)
      : work_(std::move(work_dir)), shard_count_(shard_count) {}
  const std::filesystem::path& work_dir() const { return work_; }
  int shard_count() const { return shard_count_; }
  std::filesystem::path spec() const { return work_ / "spec.json"; }
  std::filesystem::path shard_script() const { return work_ / "shards.sbatch"; }
  std::filesystem::path merge_script() const { return work_ / "merge.sbatch"; }
  std::filesystem::path shard_result(int k) const {
    return work_ / "shards" / ("shard-" + std::to_string(k) + ".json");
  }
  std::filesystem::path logs() const { return work_ / "logs"; }
  // The log of task K as Slurm names it for array job `job_id` (the array's own id).
  std::filesystem::path shard_log(int k, const std::string& job_id) const {
    return logs() / ("shard-" + std::to_string(k) + "." + job_id + ".out");
  }

 private:
  std::filesystem::path work_;
  int shard_count_;
};

// 'it'\''s' quoting for /bin/sh.
std::string ShellQuote(const std::string& s);
// The job array's script (`--array=0-(N-1)`).
std::string ShardArrayScript(const ShardLayout& layout, const ShardScriptOptions& options);
// The merge job's script: `mcbench merge` of shard files 0..N-1 into `output` (absolute).
std::string MergeScript(const ShardLayout& layout, const ShardScriptOptions& options,
                        const std::string& output);
// Creates WORK, WORK/shards and WORK/logs; false with *error naming the directory.
bool MakeLayoutDirs(const ShardLayout& layout, std::string* error);

}  // namespace mcb::slurm
