// `mcbench slurm SPEC.json --shards N -o result.json [...]`: runs a job on a Slurm cluster as a
// job array of shards plus a merge job that depends on it (slurm/shard_scripts.h lays out the
// files). --dry-run prints the scripts; --wait follows the tasks, resubmits a failed task (that
// index only) up to --max-attempts runs, and returns when the merged result is written.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <system_error>
#include <thread>

#include "cli_args.h"
#include "cli_common.h"
#include "commands.h"
#include "mcb/runner/result_json.h"
#include "slurm/shard_scripts.h"
#include "slurm/shard_tracker.h"

namespace mcb::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSlurmUsage =
    "usage: mcbench slurm SPEC.json --shards N -o result.json [--partition P] [--time T]\n"
    "                     [--cpus-per-task C] [--sbatch-arg ARG]... [--work-dir DIR] [--data ROOT]\n"
    "                     [--plugin-dir DIR]... [--dry-run] [--wait] [--max-attempts 3] [--poll 2]\n"
    "  Submits a job array of N shards (task K runs `mcbench run SPEC --shard K/N`) and a merge\n"
    "  job after it (--dependency=afterok); prints the job ids. The spec, data root, work\n"
    "  directory (default: RESULT.slurm/) and result must be on a filesystem every node sees.\n"
    "  --dry-run       print the two scripts and the sbatch commands; submit nothing\n"
    "  --wait          follow the tasks (progress on stderr), resubmit a failed task up to\n"
    "                  --max-attempts runs in all, and exit when the merged result is written\n"
    "  --sbatch-arg A  an extra \"#SBATCH A\" line in both scripts (repeatable), e.g. --sbatch-arg=--mem=2G\n";

int Fail(const std::string& message, int code) {
  PrintError("slurm", message);
  return code;
}

std::string LogTail(const fs::path& path) {
  std::string error;
  auto text = ReadFile(path.string(), &error);
  if (!text || text->empty()) return "";
  std::string tail = text->size() > 600 ? text->substr(text->size() - 600) : *text;
  while (!tail.empty() && tail.back() == '\n') tail.pop_back();
  return "\n--- " + path.string() + " (end)\n" + tail;
}

struct WaitContext {
  slurm::ShardTracker& tracker;
  slurm::SlurmClient client;
  std::string merge_id;
  std::string merge_script, output;
  std::uint64_t trials = 0, points = 0;
  std::chrono::milliseconds poll{2000};
};

std::uint64_t ShardTrials(const WaitContext& c, int k) {
  const std::uint64_t n = static_cast<std::uint64_t>(c.tracker.layout().shard_count());
  const std::uint64_t kk = static_cast<std::uint64_t>(k);
  return c.points * (c.trials > kk ? (c.trials - kk + n - 1) / n : 0);
}

// Follows the shards and the merge job to the end; the exit code.
int Wait(WaitContext& c) {
  const bool tty = isatty(STDERR_FILENO);
  std::string last_line;
  std::string error;
  bool merge_stale = false;
  int gone_merge_polls = 0;
  while (true) {
    const std::vector<slurm::ShardStatus> shards = c.tracker.Poll();  // a copy: Resubmit changes the tracker
    int done = 0, running = 0, pending = 0;
    std::uint64_t trials_done = 0, trials_total = 0;
    for (const auto& s : shards) {
      trials_total += ShardTrials(c, s.index);
      if (s.done) {
        ++done;
        trials_done += ShardTrials(c, s.index);
      } else if (s.state == slurm::TaskState::kRunning) {
        ++running;
      } else if (s.state == slurm::TaskState::kPending) {
        ++pending;
      }
    }
    for (const auto& s : shards) {
      if (!s.failed()) continue;
      const std::string log = c.tracker.layout().shard_log(s.index, s.slurm_id.substr(0, s.slurm_id.find('_'))).string();
      if (s.attempts >= c.tracker.max_attempts()) {
        std::string ignored;
        std::vector<std::string> ids = c.tracker.ActiveArrays();
        ids.push_back(c.merge_id);
        c.client.Cancel(ids, &ignored);
        return Fail("shard " + std::to_string(s.index) + " (job " + s.slurm_id + ") " +
                        slurm::TaskStateName(s.state) + " without a result after " +
                        std::to_string(s.attempts) + " attempts; log: " + log + LogTail(log),
                    kExitFailure);
      }
      auto sub = c.tracker.Resubmit(s.index, &error);
      if (!sub) return Fail("resubmitting shard " + std::to_string(s.index) + ": " + error, kExitFailure);
      std::fprintf(stderr, "%sshard %d (job %s) %s without a result; resubmitted as job %s_%d (attempt %d of %d)\n",
                   tty ? "\n" : "", s.index, s.slurm_id.c_str(), slurm::TaskStateName(s.state),
                   sub->array_id.c_str(), s.index, s.attempts + 1, c.tracker.max_attempts());
      merge_stale = true;
    }
    if (merge_stale) {  // afterok on the first array can no longer hold: a new merge job
      std::string ignored;
      c.client.Cancel({c.merge_id}, &ignored);
      std::string dep = "afterany";
      for (const std::string& id : c.tracker.AllArrays()) dep += ":" + id;
      auto id = c.client.Submit({c.merge_script, std::nullopt, dep}, &error);
      if (!id) return Fail("resubmitting the merge job: " + error, kExitFailure);
      std::fprintf(stderr, "merge job %s replaced by job %s (%s)\n", c.merge_id.c_str(), id->c_str(), dep.c_str());
      c.merge_id = *id;
      merge_stale = false;
      continue;  // poll again: the resubmitted task's state first
    }
    char line[200];
    std::snprintf(line, sizeof line, "shards %d/%zu done, %d running, %d pending; trials %llu/%llu",
                  done, shards.size(), running, pending, static_cast<unsigned long long>(trials_done),
                  static_cast<unsigned long long>(trials_total));
    if (line != last_line) {
      std::fprintf(stderr, tty ? "\r%s " : "%s\n", line);
      std::fflush(stderr);
      last_line = line;
    }
    if (c.tracker.AllDone()) {
      const slurm::TaskState m = c.client.JobState(c.merge_id);
      std::error_code ec;
      const bool written = fs::exists(c.output, ec);
      if (!slurm::IsActive(m) && written) break;
      const fs::path log = c.tracker.layout().logs() / ("merge." + c.merge_id + ".out");
      if (m == slurm::TaskState::kFailed || m == slurm::TaskState::kCancelled ||
          (m == slurm::TaskState::kCompleted && !written))
        return Fail("the merge job " + c.merge_id + " " + slurm::TaskStateName(m) + " without writing " +
                        c.output + LogTail(log), kExitFailure);
      gone_merge_polls = m == slurm::TaskState::kGone ? gone_merge_polls + 1 : 0;
      if (gone_merge_polls >= 3)
        return Fail("the merge job " + c.merge_id + " is gone from Slurm and " + c.output + " was not written" +
                        LogTail(log), kExitFailure);
    }
    std::this_thread::sleep_for(c.poll);
  }
  if (tty) std::fputc('\n', stderr);
  std::string text_error;
  auto text = ReadFile(c.output, &text_error);
  auto result = text ? ResultFromJson(*text, c.output) : Expected<JobResult>(InputError{c.output, text_error});
  if (!result.ok()) return Fail(Describe(result.error()), kExitFailure);
  std::fputs(SummaryTable(*result).c_str(), stdout);
  return kExitOk;
}

}  // namespace

int SlurmCommand(int argc, char** argv, int first) {
  for (int i = first; i < argc; ++i) {
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      std::fputs(kSlurmUsage, stdout);
      return kExitOk;
    }
  }
  std::string error;
  auto args = Args::Parse(argc, argv, first,
                          {{"output", 'o'}, {"shards"}, {"partition"}, {"time"}, {"cpus-per-task"},
                           {"sbatch-arg"}, {"work-dir"}, {"data"}, {kPluginDirOption},
                           {"dry-run", 0, false}, {"wait", 0, false}, {"max-attempts"}, {"poll"}},
                          &error);
  if (!args || args->positionals().size() != 1 || !args->Has("shards") || !args->Has("output")) {
    std::fprintf(stderr, "mcbench slurm: %s\n%s",
                 !args ? Printable(error).c_str()
                       : args->positionals().size() != 1 ? "expected exactly one SPEC.json"
                                                         : "--shards N and -o result.json are required",
                 kSlurmUsage);
    return kExitBadInput;
  }
  auto shards = ParseIntOption("shards", args->Get("shards"), 1, 10000, &error);
  auto cpus = shards ? ParseIntOption("cpus-per-task", args->Get("cpus-per-task", "1"), 1, 1024, &error) : std::nullopt;
  auto attempts = cpus ? ParseIntOption("max-attempts", args->Get("max-attempts", "3"), 1, 100, &error) : std::nullopt;
  auto poll = attempts ? ParseIntOption("poll", args->Get("poll", "2"), 1, 3600, &error) : std::nullopt;
  if (!poll) return Fail(error, kExitBadInput);
  for (const std::string& a : args->GetAll("sbatch-arg"))
    if (a.rfind("-", 0) != 0 || a.find('\n') != std::string::npos)
      return Fail("option --sbatch-arg expects one sbatch option such as --mem=2G, got \"" + a + "\"", kExitBadInput);

  const std::string spec_path = args->positionals()[0];
  auto filters = LoadFilters(args->GetAll(kPluginDirOption), &error);
  auto plan = filters ? LoadPlan(spec_path, args->Get("data"), *filters, &error) : std::nullopt;
  auto data = plan ? LoadDataRoot(args->Get("data"), &error) : std::nullopt;
  auto spec_text = data ? ReadFile(spec_path, &error) : std::nullopt;
  if (!spec_text) return Fail(error, kExitBadInput);
  if (*shards > plan->trials)
    return Fail("--shards " + std::to_string(*shards) + " is more than the job's " +
                    std::to_string(plan->trials) + " trials per point (each shard needs at least one)",
                kExitBadInput);

  std::error_code ec;
  const fs::path output = fs::absolute(args->Get("output"), ec);
  const fs::path work = fs::absolute(args->Get("work-dir", output.string() + ".slurm"), ec);
  slurm::ShardLayout layout(work, static_cast<int>(*shards));
  slurm::ShardScriptOptions o;
  o.mcbench = fs::read_symlink("/proc/self/exe", ec).string();
  o.data_root = fs::absolute(data->dir(), ec).string();
  for (const std::string& d : args->GetAll(kPluginDirOption)) o.plugin_dirs.push_back(fs::absolute(d, ec).string());
  o.job_name = "mcbench-" + plan->name;
  o.partition = args->Get("partition");
  o.time_limit = args->Get("time");
  o.cpus_per_task = static_cast<int>(*cpus);
  o.sbatch_args = args->GetAll("sbatch-arg");
  const std::string array_script = slurm::ShardArrayScript(layout, o);
  const std::string merge_script = slurm::MergeScript(layout, o, output.string());

  if (args->Has("dry-run")) {
    std::printf("# %s\n%s\n# %s\n%s\n# submit with:\n#   sbatch --parsable %s\n"
                "#   sbatch --parsable --dependency=afterok:ARRAY_ID %s\n",
                layout.shard_script().c_str(), array_script.c_str(), layout.merge_script().c_str(),
                merge_script.c_str(), layout.shard_script().c_str(), layout.merge_script().c_str());
    return kExitOk;
  }
  if (!slurm::MakeLayoutDirs(layout, &error)) return Fail(error, kExitFailure);
  for (const auto& entry : fs::directory_iterator(layout.work_dir() / "shards", ec))  // an earlier run's
    if (entry.path().extension() == ".json") fs::remove(entry.path(), ec);
  fs::remove(output, ec);
  if (!WriteFileAtomic(layout.spec().string(), *spec_text, &error) ||
      !WriteFileAtomic(layout.shard_script().string(), array_script, &error) ||
      !WriteFileAtomic(layout.merge_script().string(), merge_script, &error))
    return Fail(error, kExitFailure);

  slurm::SlurmClient client;
  slurm::ShardTracker tracker(layout, client, static_cast<int>(*attempts));
  auto array = tracker.SubmitAll(&error);
  if (!array) return Fail(error, kExitFailure);
  auto merge = client.Submit({layout.merge_script().string(), std::nullopt, "afterok:" + array->array_id}, &error);
  if (!merge) {
    std::string ignored;
    client.Cancel({array->array_id}, &ignored);
    return Fail(error, kExitFailure);
  }
  std::printf("array job %s: %d shard tasks (%s)\nmerge job %s: after the array, writes %s\n",
              array->array_id.c_str(), layout.shard_count(), layout.shard_script().c_str(),
              merge->c_str(), output.c_str());
  std::fflush(stdout);
  if (!args->Has("wait")) return kExitOk;
  WaitContext c{tracker, client, *merge, layout.merge_script().string(), output.string(),
                static_cast<std::uint64_t>(plan->trials), plan->points.size(),
                std::chrono::milliseconds(*poll * 1000)};
  return Wait(c);
}

}  // namespace mcb::cli
