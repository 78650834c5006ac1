// Whole trials of every bundled scenario with its default (or recommended) filter, one trial per
// iteration, single-threaded: BM_Trial/<scenario>. Counters: steps and particle-steps per second.
#include <benchmark/benchmark.h>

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
