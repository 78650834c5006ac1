// sbatch(1): "#SBATCH" lines before the first command; %A is the array's job id, %a the task
// index, %j a plain job's id. Options on the sbatch command line override the script's.
#include "slurm/shard_scripts.h"

#include <system_error>

namespace mcb::slurm {
namespace {

std::string Header(const ShardLayout& layout, const ShardScriptOptions& o, const std::string& name,
                   const std::string& log_pattern) {
  std::string s = "#!/bin/sh\n";
  s += "#SBATCH --job-name=" + name + "\n";
  s += "#SBATCH --output=" + (layout.logs() / log_pattern).string() + "\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(o.cpus_per_task) + "\n";
  if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time_limit.empty()) s += "#SBATCH --time=" + o.time_limit + "\n";
  for (const std::string& a : o.sbatch_args) s += "#SBATCH " + a + "\n";
  return s;
}

std::string CommonArgs(const ShardScriptOptions& o) {
  std::string s;
  if (!o.data_root.empty()) s += " --data " + ShellQuote(o.data_root);
  for (const std::string& d : o.plugin_dirs) s += " --plugin-dir " + ShellQuote(d);
  return s;
}

}  // namespace

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string ShardArrayScript(const ShardLayout& layout, const ShardScriptOptions& o) {
  const int n = layout.shard_count();
  std::string s = Header(layout, o, o.job_name, "shard-%a.%A.out");
  s.insert(s.find("#SBATCH --output"), "#SBATCH --array=0-" + std::to_string(n - 1) + "\n");
  s += "# Task K of " + std::to_string(n) + " runs the trials whose index % " + std::to_string(n) +
       " == K; N is fixed here (a resubmitted task sees SLURM_ARRAY_TASK_COUNT=1).\n";
  s += "set -eu\n";
  s += "K=\"$SLURM_ARRAY_TASK_ID\"\n";
  s += "exec " + ShellQuote(o.mcbench) + " run " + ShellQuote(layout.spec().string()) +
       " --shard \"$K/" + std::to_string(n) + "\" --threads \"${SLURM_CPUS_PER_TASK:-1}\"" +
       CommonArgs(o) + " --quiet -o " + ShellQuote((layout.work_dir() / "shards").string()) +
       "/shard-\"$K\".json\n";
  return s;
}

std::string MergeScript(const ShardLayout& layout, const ShardScriptOptions& o,
                        const std::string& output) {
  std::string s = Header(layout, o, o.job_name + "-merge", "merge.%j.out");
  s += "set -eu\n";
  s += "exec " + ShellQuote(o.mcbench) + " merge";
  for (int k = 0; k < layout.shard_count(); ++k) s += " " + ShellQuote(layout.shard_result(k).string());
  s += " -o " + ShellQuote(output) + "\n";
  return s;
}

bool MakeLayoutDirs(const ShardLayout& layout, std::string* error) {
  for (const auto& dir : {layout.work_dir(), layout.work_dir() / "shards", layout.logs()}) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
      *error = "cannot create " + dir.string() + ": " + ec.message();
      return false;
    }
  }
  return true;
}

}  // namespace mcb::slurm
