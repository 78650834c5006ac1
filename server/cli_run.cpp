// `mcbench run SPEC.json [-o result.json] [--csv trials.csv] [--data ROOT] [--threads N]`
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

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

}  // namespace

int RunCommand(int argc, char** argv, int first) {
  std::string error;
  auto args = Args::Parse(argc, argv, first,
                          {{"output", 'o'}, {"csv"}, {"data"}, {"threads"}, {"shard"}, {"quiet", 'q', false},
                           {kPluginDirOption}},
                          &error);
  if (!args || args->positionals().size() != 1) {
    std::fprintf(stderr, "mcbench run: %s\nusage: mcbench run SPEC.json [-o result.json] [--csv "
                         "trials.csv] [--data ROOT] [--threads N] [--shard K/N] [--plugin-dir DIR]... "
                         "[--quiet]\n",
                 args ? "expected exactly one SPEC.json" : error.c_str());
    return kExitBadInput;
  }
  RunOptions options;
  if (args->Has("threads")) {
    auto t = ParseIntOption("threads", args->Get("threads"), 1, 256, &error);
    if (!t) {
      std::fprintf(stderr, "mcbench run: %s\n", error.c_str());
      return kExitBadInput;
    }
    options.threads = static_cast<int>(*t);
  }
  if (args->Has("shard") && !ParseShard(args->Get("shard"), &options, &error)) {
    std::fprintf(stderr, "mcbench run: %s\n", error.c_str());
    return kExitBadInput;
  }
  auto filters = LoadFilters(args->GetAll(kPluginDirOption), &error);
  auto plan = filters ? LoadPlan(args->positionals()[0], args->Get("data"), *filters, &error)
                      : std::nullopt;
  if (!plan) {
    std::fprintf(stderr, "mcbench run: %s\n", error.c_str());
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
    std::fprintf(stderr, "mcbench run: %s\n", error.c_str());
    return kExitFailure;
  }
  if (args->Has("csv") && !WriteFileAtomic(args->Get("csv"), TrialsToCsv(result), &error)) {
    std::fprintf(stderr, "mcbench run: %s\n", error.c_str());
    return kExitFailure;
  }
  if (!args->Has("quiet")) std::fputs(SummaryTable(result).c_str(), stdout);  // --quiet: files only
  return kExitOk;
}

}  // namespace mcb::cli
