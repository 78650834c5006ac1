// `mcbench worker`: runs one stored job of the service in this process, which the service
// started for it (serve/worker_process.h). Plans the job from its stored spec, reuses its
// stored trials, runs the rest with RunJob, writes each finished trial to the store
// (TrialWriter; SQLite WAL lets the service read and write meanwhile) and reports on
// --report-fd (serve/worker_protocol.h). It never changes the job's status: the service does.
// SIGTERM stops it at the next trial boundary with a partial (cancelled) result.
// Exit codes: 0 a result was reported; 1 the job failed (E frame); 2 bad arguments or the
// spec no longer plans; 3 out of memory.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <new>
#include <string>
#include <thread>

#include "cli_args.h"
#include "cli_common.h"
#include "commands.h"
#include "mcb/runner/monte_carlo.h"
#include "mcb/runner/result_json.h"
#include "serve/event_log.h"
#include "serve/job_store.h"
#include "serve/planner.h"
#include "serve/trial_writer.h"
#include "serve/worker_protocol.h"

namespace mcb::cli {
namespace {

constexpr const char* kWorkerUsage =
    "usage: mcbench worker --db PATH --job ID --report-fd FD [--data ROOT] [--threads N]\n"
    "                      [--plugin-dir DIR]...\n"
    "  runs one job of `mcbench serve` (the service starts it; not meant to be run by hand)\n";
constexpr int kExitOutOfMemory = 3;

// The one process-wide flag: a signal handler can reach nothing else. Set by SIGTERM.
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void OnTerm(int) { g_stop.store(true); }

// Sends the progress every 100 ms until destroyed.
class ProgressTicker {
 public:
  ProgressTicker(serve::WorkerReporter& reporter, const std::atomic<std::uint64_t>& done)
      : thread_([this, &reporter, &done] {
          std::unique_lock lock(mutex_);
          while (!stop_) {
            cv_.wait_for(lock, std::chrono::milliseconds(100));
            reporter.Progress(done.load());
          }
        }) {}
  ~ProgressTicker() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread thread_;  // last: starts after the members above exist
};

JobLimits NoLimits() {  // the service checked the spec against its limits when it accepted it
  JobLimits l;
  l.max_trials = l.max_points = l.max_total_trials = std::numeric_limits<std::int64_t>::max();
  l.max_particle_steps = std::numeric_limits<double>::infinity();
  l.max_threads = std::numeric_limits<int>::max();
  l.max_spec_bytes = std::numeric_limits<std::size_t>::max();
  return l;
}

int RunWorker(const Args& args, int threads, serve::WorkerReporter& reporter) {
  std::string error;
  auto fail = [&](const std::string& message, int code) {
    reporter.Error(message);
    return code;
  };
  auto store = serve::JobStore::Open(args.Get("db"), &error);
  if (!store) return fail(error, kExitFailure);
  auto job = store->Get(args.Get("job"));
  if (!job) return fail("job " + args.Get("job") + " is not in the store", kExitFailure);
  auto data = LoadDataRoot(args.Get("data"), &error);
  auto catalog = data ? LoadCatalog(&error) : std::nullopt;
  if (!catalog) return fail(error, kExitBadInput);
  auto filters = LoadFilters(args.GetAll(kPluginDirOption), &error);
  if (!filters) return fail(error, kExitBadInput);
  serve::Planner planner(*data, *catalog, NoLimits(), &*filters);
  auto plan = planner.Plan(job->spec);
  if (!plan.ok())
    return fail("the stored spec no longer plans: " + Describe(plan.error()), kExitBadInput);

  std::map<std::pair<std::size_t, std::uint64_t>, TrialOutcome> completed;
  for (const auto& [key, text] : store->LoadTrials(job->id)) {
    auto outcome = TrialOutcomeFromJson(text);
    if (!outcome.ok() || key.first < 0 || key.second < 0 ||
        static_cast<std::size_t>(key.first) >= plan->points.size() || key.second >= plan->trials)
      continue;  // unreadable or foreign: the trial is simply run again
    completed.emplace(std::pair{static_cast<std::size_t>(key.first),
                                static_cast<std::uint64_t>(key.second)},
                      std::move(*outcome));
  }
  reporter.Started(static_cast<std::uint64_t>(plan->trials) * plan->points.size(), completed.size());

  serve::EventLog log(stderr);
  serve::TrialWriter writer(*store, log);
  std::atomic<std::uint64_t> done{0};
  RunOptions run;
  run.threads = threads;
  run.trials_done = &done;
  run.cancel = &g_stop;
  run.completed = &completed;
  const std::string id = job->id;
  run.on_trial = [&](std::size_t point, std::uint64_t trial, const TrialOutcome& outcome) {
    writer.Add(serve::TrialRow{id, static_cast<std::int64_t>(point),
                               static_cast<std::int64_t>(trial), TrialOutcomeToJson(outcome)});
  };
  JobResult result;
  {
    ProgressTicker ticker(reporter, done);
    try {
      result = RunJob(*plan, run);
    } catch (const std::bad_alloc&) {
      writer.Flush();
      throw;
    } catch (const std::exception& e) {
      writer.Flush();
      return fail(std::string("the engine failed: ") + e.what(), kExitFailure);
    }
    writer.Flush();
  }
  reporter.Progress(done.load());
  reporter.Result(ResultToJson(result), TrialsToCsv(result));
  return kExitOk;
}

}  // namespace

int WorkerCommand(int argc, char** argv, int first) {
  std::string error;
  auto args = Args::Parse(argc, argv, first,
                          {{"db"}, {"job"}, {"data"}, {"threads"}, {"report-fd"}, {kPluginDirOption}},
                          &error);
  if (!args || !args->positionals().empty() || !args->Has("db") || !args->Has("job") ||
      !args->Has("report-fd")) {
    std::fprintf(stderr, "mcbench worker: %s\n%s",
                 !args ? Printable(error).c_str() : "needs --db, --job and --report-fd", kWorkerUsage);
    return kExitBadInput;
  }
  auto fd = ParseIntOption("report-fd", args->Get("report-fd"), 0, 1 << 20, &error);
  auto threads = fd && args->Has("threads")
                     ? ParseIntOption("threads", args->Get("threads"), 0, 1024, &error)
                     : std::optional<long long>(0);
  if (!fd || !threads) {
    PrintError("worker", error);
    return kExitBadInput;
  }
  struct sigaction term {};
  term.sa_handler = OnTerm;
  sigemptyset(&term.sa_mask);
  sigaction(SIGTERM, &term, nullptr);
  sigaction(SIGINT, &term, nullptr);

  serve::WorkerReporter reporter(static_cast<int>(*fd));
  try {
    return RunWorker(*args, static_cast<int>(*threads), reporter);
  } catch (const std::bad_alloc&) {
    reporter.Error("the job ran out of memory (std::bad_alloc; the service's --job-memory-limit "
                   "may be too small for it)");
    return kExitOutOfMemory;
  } catch (const std::exception& e) {
    reporter.Error(std::string("the worker failed: ") + e.what());
    return kExitFailure;
  }
}

}  // namespace mcb::cli
