// Whole trials of every bundled scenario with its default (or recommended) filter, one trial per
// iteration, single-threaded: BM_Trial/<scenario>. Counters: steps and particle-steps per second.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mcb/runner/job_spec.h"

namespace {

struct Fixture {
  std::shared_ptr<const mcb::TrialRunner> runner;
  std::string error;
};

Fixture PlanScenario(const std::string& name, const mcb::ScenarioEntry& entry) {
  Fixture f;
  auto data = mcb::DataRoot::Find("");
  if (!data.ok()) {
    f.error = mcb::Describe(data.error());
    return f;
  }
  auto catalog = mcb::ScenarioCatalog::Load(mcb::ScenarioCatalog::DefaultDir());
  if (!catalog.ok()) {
    f.error = mcb::Describe(catalog.error());
    return f;
  }
  std::string filter;
  if (entry.recommended_filter_json.empty())
    filter = entry.robot == "rail" ? R"(, "filter": {"type": "ekf"})"
                                   : R"(, "filter": {"type": "particle", "particles": 1000})";
  const std::string spec = R"({"version": 1, "scenario": ")" + name + "\"" + filter + "}";
  auto plan = mcb::PlanJob(spec, *data, *catalog);
  if (!plan.ok()) {
    f.error = mcb::Describe(plan.error());
    return f;
  }
  f.runner = plan->points[0].runner;
  return f;
}

void BM_Trial(benchmark::State& state, std::string name, mcb::ScenarioEntry entry) {
  const Fixture f = PlanScenario(name, entry);
  if (!f.runner) {
    state.SkipWithError(f.error.c_str());
    return;
  }
  std::uint64_t trial = 0, steps = 0, particle_steps = 0;
  for (auto _ : state) {
    const mcb::TrialOutcome o = f.runner->Run(mcb::TrialContext{1, trial++}, nullptr);
    benchmark::DoNotOptimize(o.metrics);
    steps += o.steps;
    particle_steps += o.particle_steps;
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  if (particle_steps > 0)
    state.counters["particle_steps_per_s"] =
        benchmark::Counter(static_cast<double>(particle_steps), benchmark::Counter::kIsRate);
}

// Planning a one-trial lab job (reading and fitting the recorded run, placing the lab grid):
// /0 without the on-disk cache (the grid alignment computed every time), /1 with a warm one
// (a fresh DataCache per iteration, as each CLI run has).
void BM_PlanLabJob(benchmark::State& state) {
  auto data = mcb::DataRoot::Find("");
  auto catalog = mcb::ScenarioCatalog::Load(mcb::ScenarioCatalog::DefaultDir());
  if (!data.ok() || !catalog.ok()) {
    state.SkipWithError("no data root or scenario catalog");
    return;
  }
  const std::string spec = R"({"version": 1, "scenario": "lab-recorded", "trials": 1,
      "filter": {"type": "particle", "particles": 1000, "init": {"type": "pose"}}})";
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("mcb_bench_cache_" + std::to_string(::getpid()));
  const mcb::DiskCache disk = state.range(0) == 1 ? mcb::DiskCache(dir) : mcb::DiskCache();
  for (auto _ : state) {
    mcb::DataCache cache(disk);
    auto plan = mcb::PlanJob(spec, *data, *catalog, mcb::JobLimits{}, cache);
    if (!plan.ok()) {
      state.SkipWithError(mcb::Describe(plan.error()).c_str());
      break;
    }
    benchmark::DoNotOptimize(plan->points.size());
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_PlanLabJob)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  auto catalog = mcb::ScenarioCatalog::Load(mcb::ScenarioCatalog::DefaultDir());
  if (catalog.ok()) {
    for (const auto& e : catalog->entries())
      benchmark::RegisterBenchmark(("BM_Trial/" + e.name).c_str(), BM_Trial, e.name, e)
          ->Unit(benchmark::kMillisecond)
          ->MinTime(1.0);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
