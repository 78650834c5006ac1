// `mcbench run SPEC.json [-o result.json] [--csv trials.csv] [--data ROOT] [--threads N]
// [--shard K/N|auto]`
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "cli_args.h"
#include "cli_common.h"
#include "commands.h"
#include "mcb/runner/job_spec.h"
#include "mcb/runner/monte_carlo.h"
#include "mcb/runner/result_json.h"

namespace mcb::cli {
namespace {

// Draws "[#####.....] 412/1000 trials  41%  eta 3s" on stderr until stopped.
class ProgressBar {
 public:
  ProgressBar(std::uint64_t total, std::atomic<std::uint64_t>* done) : total_(total), done_(done) {
    thread_ = std::thread([this] { Loop(); });
  }
  ~ProgressBar() {
    stop_ = true;
    thread_.join();
    Draw();
    std::fputc('\n', stderr);
  }

 private:
  void Loop() {
    while (!stop_) {
      Draw();
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  void Draw() {
    const std::uint64_t done = done_->load();
    const double frac = total_ ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = done > 0 ? elapsed * (1.0 - frac) / frac : 0.0;
    char bar[31];
    const int fill = static_cast<int>(frac * 30);
    for (int i = 0; i < 30; ++i) bar[i] = i < fill ? '#' : '.';
    bar[30] = '\0';
    std::fprintf(stderr, "\r[%s] %llu/%llu trials %3d%%  eta %.0fs ", bar,
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(total_),
                 static_cast<int>(frac * 100), eta);
    std::fflush(stderr);
  }
  std::uint64_t total_;
  std::atomic<std::uint64_t>* done_;
  std::atomic<bool> stop_{false};
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::thread thread_;
};

// "K/N" with 0 <= K < N: this run does the trials whose index % N == K.
bool ParseShard(const std::string& value, RunOptions* options, std::string* error) {
  const auto slash = value.find('/');
  std::string e1, e2;
  auto k = slash == std::string::npos ? std::nullopt : ParseIntOption("shard", value.substr(0, slash), 0, 1 << 20, &e1);
  auto n = slash == std::string::npos ? std::nullopt : ParseIntOption("shard", value.substr(slash + 1), 1, 1 << 20, &e2);
  if (!k || !n || *k >= *n) {
    *error = "option --shard expects K/N with 0 <= K < N (e.g. 0/4), got \"" + value + "\"";
    return false;
  }
  options->shard_index = static_cast<std::uint64_t>(*k);
  options->shard_count = static_cast<std::uint64_t>(*n);
  return true;
}

// `--shard auto`: K/N from the launcher's environment: a Slurm array task (SLURM_ARRAY_TASK_ID,
// with N from MCBENCH_SHARD_COUNT, since SLURM_ARRAY_TASK_COUNT is 1 for a resubmitted task),
// an srun step (SLURM_PROCID/SLURM_NTASKS), Open MPI (OMPI_COMM_WORLD_RANK/SIZE), a PMI
// launcher such as MPICH or Intel MPI (PMI_RANK/SIZE). Launchers nest (mpirun inside an sbatch
// script sees SLURM_PROCID=0/SLURM_NTASKS=1 too), so a pair with N = 1 yields to one with
// N > 1; two pairs with N > 1 must agree. A half-set pair or a bad number is an error.
bool ShardFromEnvironment(RunOptions* options, std::string* error) {
  struct Pair { const char* rank; const char* size; };
  constexpr Pair kPairs[] = {{"SLURM_ARRAY_TASK_ID", "MCBENCH_SHARD_COUNT"},
                             {"SLURM_PROCID", "SLURM_NTASKS"},
                             {"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE"},
                             {"PMI_RANK", "PMI_SIZE"}};
  struct Found { const Pair* pair; long long k, n; };
  std::vector<Found> found;
  for (const Pair& p : kPairs) {
    const char* rank = std::getenv(p.rank);
    const char* size = std::getenv(p.size);
    if (!rank && !size) continue;
    if (!rank || !size) {
      *error = std::string("--shard auto: ") + (rank ? p.rank : p.size) + " is set but " +
               (rank ? p.size : p.rank) + " is not" +
               (std::string(p.rank) == "SLURM_ARRAY_TASK_ID"
                    ? " (in a job array, export MCBENCH_SHARD_COUNT=N or use --shard $SLURM_ARRAY_TASK_ID/N)"
                    : "");
      return false;
    }
    std::string e1, e2;
    auto k = ParseIntOption(p.rank, rank, 0, 1 << 20, &e1);
    auto n = ParseIntOption(p.size, size, 1, 1 << 20, &e2);
    if (!k || !n || *k >= *n) {
      *error = std::string("--shard auto: ") + p.rank + "=" + rank + " and " + p.size + "=" + size +
               " do not make a shard K/N with 0 <= K < N";
      return false;
    }
    found.push_back({&p, *k, *n});
  }
  if (found.empty()) {
    *error = "--shard auto: no launcher environment found (expected SLURM_ARRAY_TASK_ID with "
             "MCBENCH_SHARD_COUNT, SLURM_PROCID/SLURM_NTASKS, OMPI_COMM_WORLD_RANK/SIZE or "
             "PMI_RANK/PMI_SIZE)";
    return false;
  }
  const Found* chosen = &found.front();
  for (const Found& f : found) {
    if (f.n == 1) continue;
    if (chosen->n == 1) {
      chosen = &f;
    } else if (f.k != chosen->k || f.n != chosen->n) {
      *error = std::string("--shard auto: the environment is inconsistent: ") + chosen->pair->rank + "/" +
               chosen->pair->size + " give " + std::to_string(chosen->k) + "/" + std::to_string(chosen->n) +
               " but " + f.pair->rank + "/" + f.pair->size + " give " + std::to_string(f.k) + "/" +
               std::to_string(f.n);
      return false;
    }
  }
  options->shard_index = static_cast<std::uint64_t>(chosen->k);
  options->shard_count = static_cast<std::uint64_t>(chosen->n);
  return true;
}

}  // namespace

int RunCommand(int argc, char** argv, int first) {
  std::string error;
  auto args = Args::Parse(argc, argv, first,
                          {{"output", 'o'}, {"csv"}, {"data"}, {"threads"}, {"shard"}, {"quiet", 'q', false},
                           {kPluginDirOption}},
                          &error);
  if (!args || args->positionals().size() != 1) {
    std::fprintf(stderr, "mcbench run: %s\nusage: mcbench run SPEC.json [-o result.json] [--csv "
                         "trials.csv] [--data ROOT] [--threads N] [--shard K/N|auto] [--plugin-dir DIR]... "
                         "[--quiet]\n",
                 args ? "expected exactly one SPEC.json" : Printable(error).c_str());
    return kExitBadInput;
  }
  RunOptions options;
  if (args->Has("threads")) {
    auto t = ParseIntOption("threads", args->Get("threads"), 1, 256, &error);
    if (!t) {
      PrintError("run", error);
      return kExitBadInput;
    }
    options.threads = static_cast<int>(*t);
  }
  if (args->Has("shard") && !(args->Get("shard") == "auto" ? ShardFromEnvironment(&options, &error)
                                                          : ParseShard(args->Get("shard"), &options, &error))) {
    PrintError("run", error);
    return kExitBadInput;
  }
  auto filters = LoadFilters(args->GetAll(kPluginDirOption), &error);
  auto plan = filters ? LoadPlan(args->positionals()[0], args->Get("data"), *filters, &error)
                      : std::nullopt;
  if (!plan) {
    PrintError("run", error);
    return kExitBadInput;
  }
  std::atomic<std::uint64_t> done{0};
  options.trials_done = &done;
  JobResult result;
  {
    const bool show = !args->Has("quiet") && isatty(STDERR_FILENO);
    const std::uint64_t per_point = (static_cast<std::uint64_t>(plan->trials) - options.shard_index +
                                     options.shard_count - 1) / options.shard_count;
    const std::uint64_t total = per_point * plan->points.size();
    std::optional<ProgressBar> bar;
    if (show) bar.emplace(total, &done);
    result = RunJob(*plan, options);
  }
  if (args->Has("output") && !WriteFileAtomic(args->Get("output"), ResultToJson(result), &error)) {
    PrintError("run", error);
    return kExitFailure;
  }
  if (args->Has("csv") && !WriteFileAtomic(args->Get("csv"), TrialsToCsv(result), &error)) {
    PrintError("run", error);
    return kExitFailure;
  }
  if (!args->Has("quiet")) std::fputs(SummaryTable(result).c_str(), stdout);  // --quiet: files only
  return kExitOk;
}

}  // namespace mcb::cli
