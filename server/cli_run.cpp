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

}  // namespace

int RunCommand(int argc, char** argv, int first) {
  std::string error;
  auto args = Args::Parse(argc, argv, first,
                          {{"output", 'o'}, {"csv"}, {"data"}, {"threads"}, {"quiet", 'q', false}},
                          &error);
  if (!args || args->positionals().size() != 1) {
    std::fprintf(stderr, "mcbench run: %s\nusage: mcbench run SPEC.json [-o result.json] [--csv "
                         "trials.csv] [--data ROOT] [--threads N] [--quiet]\n",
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
  const std::string spec_path = args->positionals()[0];
  auto text = ReadFile(spec_path, &error);
  auto data = text ? LoadDataRoot(args->Get("data"), &error) : std::nullopt;
  auto catalog = data ? LoadCatalog(&error) : std::nullopt;
  if (!catalog) {
    std::fprintf(stderr, "mcbench run: %s\n", error.c_str());
    return kExitBadInput;
  }
  auto plan = PlanJob(*text, *data, *catalog);
  if (!plan.ok()) {
    std::fprintf(stderr, "mcbench run: bad spec %s: %s\n", spec_path.c_str(),
                 Describe(plan.error()).c_str());
    return kExitBadInput;
  }
  std::atomic<std::uint64_t> done{0};
  options.trials_done = &done;
  JobResult result;
  {
    const bool show = !args->Has("quiet") && isatty(STDERR_FILENO);
    const std::uint64_t total = static_cast<std::uint64_t>(plan->trials) * plan->points.size();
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
  std::fputs(SummaryTable(result).c_str(), stdout);
  return kExitOk;
}

}  // namespace mcb::cli
