// The rail robot's EKF, one filter step per iteration (predict with the fitted motion model,
// then a scalar update per sensor), single-threaded. BM_StepEkfRail: the one-state filter's
// predict and three updates (RailPredict, RailUpdate). BM_StepEkfRailDefault: the default EKF
// (RailFilterConfig{}: sonar1, ir3, ir4 with the speed-error state and the sensors' error states,
// lock-out, hold at rest) through its estimator interface, the Step a trial calls. The models
// are fitted from the recorded calibration.csv / training1.csv and the readings replayed from
// training1.csv. Counters: steps_per_s and bytes/s (readings consumed per step).
#include <benchmark/benchmark.h>

#include <array>
#include <memory>
#include <string>

#include "mcb/robots/rail/calib/rail_calibration.h"
#include "mcb/core/data_root.h"
#include "mcb/robots/rail/rail_ekf.h"
#include "mcb/robots/rail/rail_ekf_estimator.h"
#include "mcb/robots/rail/rail_log.h"
#include "mcb/robots/rail/rail_models.h"
#include "mcb/stats/chi_square.h"

namespace {

struct RailFixture {
  mcb::RailModels models;
  mcb::RailLog log;
  std::vector<double> speed_mps;
  std::string error;
};

RailFixture LoadRail() {
  RailFixture f;
  auto root = mcb::DataRoot::Find("");
  if (!root.ok()) {
    f.error = mcb::Describe(root.error());
    return f;
  }
  auto read = [&](const char* rel) -> mcb::Expected<mcb::RailLog> {
    auto file = root->ResolveFile(rel, "bench");
    if (!file.ok()) return file.error();
    return mcb::ReadRailLog(*file, rel);
  };
  auto calibration = read("enmt482/rail/calibration.csv");
  auto training = read("enmt482/rail/training1.csv");
  if (!calibration.ok() || !training.ok()) {
    f.error = mcb::Describe(calibration.ok() ? training.error() : calibration.error());
    return f;
  }
  auto models = mcb::CalibrateRail(*calibration, *training, mcb::RailCalibrationOptions{});
  if (!models.ok()) {
    f.error = mcb::Describe(models.error());
    return f;
  }
  f.models = *models;
  f.log = std::move(*training);
  f.speed_mps = mcb::ModelledSpeeds(f.models.motion, f.log.time_s, f.log.command_mps);
  return f;
}

void BM_StepEkfRail(benchmark::State& state) {
  const RailFixture f = LoadRail();
  if (!f.error.empty() || f.log.size() < 2) {
    state.SkipWithError(f.error.empty() ? "training1.csv has fewer than 2 rows" : f.error.c_str());
    return;
  }
  constexpr std::array<mcb::RailSensor, 3> kSensors = {mcb::RailSensor::kSonar1, mcb::RailSensor::kIr3,
                                                      mcb::RailSensor::kIr4};
  mcb::RailProcessNoise q;
  q.q_m2_per_s = f.models.motion.q_m2_per_s;
  q.x_min_m = f.models.motion.wall_stop_m;
  q.x_max_m = f.models.motion.far_stop_m;
  const double gate_chi2 = mcb::ChiSquareQuantile(0.99, 1);
  mcb::RailBelief b;
  b.x_m = f.log.range_m.empty() ? 1.5 : f.log.range_m[0];
  std::size_t k = 1;
  std::uint64_t accepted = 0;
  for (auto _ : state) {
    const double dt_s = f.log.time_s[k] - f.log.time_s[k - 1];
    mcb::RailPredict(&b, f.speed_mps[k - 1], dt_s, q);
    for (mcb::RailSensor s : kSensors) {
      double nis = 0.0;
      const auto& model = f.models.sensors[static_cast<int>(s)];
      accepted += mcb::RailUpdate(&b, model, f.log.of(s)[k], 0.0, gate_chi2, &nis) == mcb::UpdateResult::kAccepted;
    }
    benchmark::DoNotOptimize(b);
    if (++k == f.log.size()) {  // replay the run again from the start
      k = 1;
      b = mcb::RailBelief{};
      b.x_m = f.log.range_m.empty() ? 1.5 : f.log.range_m[0];
    }
  }
  const double steps = static_cast<double>(state.iterations());
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["accepted_fraction"] = static_cast<double>(accepted) / (steps * kSensors.size());
  state.SetBytesProcessed(static_cast<std::int64_t>(steps) * static_cast<std::int64_t>(
                              (kSensors.size() + 2) * sizeof(double)));  // readings, time, speed
}
BENCHMARK(BM_StepEkfRail)->Unit(benchmark::kNanosecond);

void BM_StepEkfRailDefault(benchmark::State& state) {
  RailFixture f = LoadRail();
  if (!f.error.empty() || f.log.size() < 2) {
    state.SkipWithError(f.error.empty() ? "training1.csv has fewer than 2 rows" : f.error.c_str());
    return;
  }
  mcb::RailFilterConfig config;  // the defaults
  config.motion = f.models.motion;
  auto models = std::make_shared<const mcb::RailModels>(f.models);
  auto log = std::make_shared<const mcb::RailLog>(f.log);
  const mcb::RailEstimatorFactory factory = mcb::MakeRailEkfFactory(config, models, log);
  mcb::RailScenarioInfo info;
  info.models = models.get();
  info.init_x_m = log->range_m.empty() ? 1.5 : log->range_m[0];
  auto make = [&] { return factory(info, mcb::EstimatorStreams{}).estimator; };
  std::unique_ptr<mcb::RailEstimator> ekf = make();
  // The trial runner's inputs, built once: the step loop below only hands them over.
  std::vector<mcb::RailStepInput> inputs(log->size());
  for (std::size_t k = 0; k < log->size(); ++k) {
    mcb::RailStepInput& in = inputs[k];
    in.index = k;
    in.time_s = log->time_s[k];
    in.dt_s = k == 0 ? 0.0 : log->time_s[k] - log->time_s[k - 1];
    in.v_cmd_mps = log->command_mps[k];
    in.model_speed_mps = f.speed_mps[k];
    for (int s = 0; s < mcb::kRailSensorCount; ++s)
      in.readings[static_cast<std::size_t>(s)] = log->of(static_cast<mcb::RailSensor>(s))[k];
  }
  mcb::Belief belief;
  std::size_t k = 0;
  std::uint64_t used = 0, bad = 0;
  for (auto _ : state) {
    bad += !ekf->Step(inputs[k], &belief).ok;
    used += static_cast<std::uint64_t>(belief.measurements_used);
    benchmark::DoNotOptimize(belief);
    if (++k == inputs.size()) {  // replay the run again from the start, with a new filter
      k = 0;
      ekf = make();
    }
  }
  if (bad > 0) state.SkipWithError("a step failed");
  const double steps = static_cast<double>(state.iterations());
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["used_per_step"] = static_cast<double>(used) / steps;
  state.SetBytesProcessed(static_cast<std::int64_t>(steps) *
                          static_cast<std::int64_t>((3 + 2) * sizeof(double)));
}
BENCHMARK(BM_StepEkfRailDefault)->Unit(benchmark::kNanosecond);

}  // namespace
