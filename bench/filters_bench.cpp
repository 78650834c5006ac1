// The rail robot's EKF, one filter step per iteration (predict with the fitted motion model,
// then a scalar update per sensor), single-threaded: BM_StepEkfRail. The models are fitted
// from the recorded calibration.csv / training1.csv and the readings replayed from
// training1.csv. Counters: steps_per_s and bytes/s (readings consumed per step).
#include <benchmark/benchmark.h>

#include <array>
#include <string>

#include "mcb/robots/rail/calib/rail_calibration.h"
#include "mcb/core/data_root.h"
#include "mcb/robots/rail/rail_ekf.h"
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

}  // namespace
