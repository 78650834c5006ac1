#include "mcb/runner/monte_carlo.h"

#include <sys/resource.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <mutex>
#include <thread>

#include "core/simd_dispatch.h"

namespace mcb {
namespace {

using Clock = std::chrono::steady_clock;

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown";
}

std::int64_t PeakRssBytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<std::int64_t>(u.ru_maxrss) * 1024;  // Linux reports KiB
}

int ResolveThreads(const JobPlan& plan, const RunOptions& options) {
  if (options.threads > 0) return options.threads;
  if (plan.threads > 0) return plan.threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

PointTiming Timing(const std::vector<TrialOutcome>& outcomes, double wall_s) {
  PointTiming t;
  t.wall_s = wall_s;
  std::vector<double> walls, step_ns;
  double particle_steps = 0, busy_s = 0;
  for (const auto& o : outcomes) {
    walls.push_back(o.wall_s);
    if (o.steps > 0) step_ns.push_back(1e9 * o.wall_s / static_cast<double>(o.steps));
    particle_steps += static_cast<double>(o.particle_steps);
    busy_s += o.wall_s;
  }
  t.trial_wall_s = Summarize(walls);
  if (!step_ns.empty()) {
    std::sort(step_ns.begin(), step_ns.end());
    t.step_ns_p50 = PercentileSorted(step_ns, 0.50);
    t.step_ns_p99 = PercentileSorted(step_ns, 0.99);
  }
  if (busy_s > 0) t.particle_steps_per_s = particle_steps / busy_s;
  if (wall_s > 0) t.trials_per_s = static_cast<double>(outcomes.size()) / wall_s;
  return t;
}

// Adds a finished trial's per-step NEES to its point's sums (integers: the order trials finish
// in does not matter) and drops the series, so a point of a million trials stays small.
void KeepStepNees(TrialOutcome* o, StepNeesSums* sums, std::mutex* mutex) {
  if (o->nees_micro.empty()) return;
  if (mutex != nullptr) {
    std::lock_guard<std::mutex> lock(*mutex);
    sums->Add(*o);
  } else {
    sums->Add(*o);
  }
  o->nees_micro = {};
}

}  // namespace

EngineInfo CurrentEngineInfo(int threads) {
  EngineInfo e;
  e.version = MCB_VERSION;
  e.git_revision = MCB_GIT_REVISION;
  e.build_type = MCB_BUILD_TYPE;
  e.compiler = std::string("gcc ") + __VERSION__;
  e.cpu = CpuModel();
  e.threads = threads;
  e.simd = simd::LevelName(simd::ActiveLevel());
  return e;
}

JobResult RunJob(const JobPlan& plan, const RunOptions& options) {
  MCB_ASSERT(options.shard_count >= 1 && options.shard_index < options.shard_count, "bad shard");
  const int threads = ResolveThreads(plan, options);
  JobResult result;
  result.name = plan.name;
  result.seed = plan.seed;
  result.trials = plan.trials;
  result.metrics = plan.metrics;
  result.sweep_method = plan.sweep_method;
  result.design = plan.design;
  result.spec_json = plan.spec_json;
  result.shard_index = options.shard_index;
  result.shard_count = options.shard_count;
  result.engine = CurrentEngineInfo(threads);

  std::vector<std::uint64_t> indices;
  for (auto t = options.shard_index; t < static_cast<std::uint64_t>(plan.trials); t += options.shard_count)
    indices.push_back(t);

  tbb::task_arena arena(threads);
  const auto job_start = Clock::now();
  for (std::size_t point_index = 0; point_index < plan.points.size(); ++point_index) {
    const PointPlan& point = plan.points[point_index];
    PointResult pr;
    pr.params = point.params;
    std::vector<TrialOutcome> outcomes(indices.size());
    std::vector<char> ran(indices.size(), 0);
    if (options.completed != nullptr) {
      for (std::size_t i = 0; i < indices.size(); ++i) {
        auto it = options.completed->find({point_index, indices[i]});
        if (it == options.completed->end()) continue;
        outcomes[i] = it->second;
        KeepStepNees(&outcomes[i], &pr.step_nees, nullptr);
        ran[i] = 1;
        if (options.trials_done != nullptr) options.trials_done->fetch_add(1, std::memory_order_relaxed);
      }
    }
    std::mutex sums_mutex;
    const auto point_start = Clock::now();
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, indices.size(), 1),
                        [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
          if (ran[i]) continue;
          if (options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed)) return;
          const auto start = Clock::now();
          outcomes[i] = point.runner->Run(TrialContext{plan.seed, indices[i]}, nullptr);
          outcomes[i].wall_s = std::chrono::duration<double>(Clock::now() - start).count();
          ran[i] = 1;
          if (options.on_trial) options.on_trial(point_index, indices[i], outcomes[i]);
          KeepStepNees(&outcomes[i], &pr.step_nees, &sums_mutex);
          if (options.trials_done != nullptr) options.trials_done->fetch_add(1, std::memory_order_relaxed);
        }
      });
    });
    const double wall = std::chrono::duration<double>(Clock::now() - point_start).count();
    for (std::size_t i = 0; i < indices.size(); ++i) {
      if (!ran[i]) continue;
      pr.trial_indices.push_back(indices[i]);
      pr.outcomes.push_back(std::move(outcomes[i]));
    }
    pr.timing = Timing(pr.outcomes, wall);
    result.points.push_back(std::move(pr));
    if (options.cancel != nullptr && options.cancel->load()) {
      result.cancelled = true;
      break;
    }
  }
  result.wall_s = std::chrono::duration<double>(Clock::now() - job_start).count();
  result.peak_rss_bytes = PeakRssBytes();
  return result;
}

}  // namespace mcb
