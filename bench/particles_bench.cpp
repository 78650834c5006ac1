// Planar particle filter kernels over N = 1e2..1e6 particles, single-threaded:
//   BM_PredictPlanarOdometry  odometry motion model (rot1/trans/rot2 noise per particle)
//   BM_PredictPlanarVelocity  velocity motion model (Thrun Table 5.3)
//   BM_WeighPlanarBeacons     two beacon sightings of the recorded lab map weighed per particle
//   BM_Resample<Scheme>Planar normalise + draw N ancestors + gather the three state columns
// Counters: particle_steps_per_s (particles processed per second) and bytes/s (state columns
// read and written per iteration).
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mcb/core/data_root.h"
#include "mcb/core/random.h"
#include "mcb/robots/planar/beacon_sensor_model.h"
#include "mcb/robots/planar/planar_motion_model.h"
#include "mcb/robots/planar/planar_particles.h"
#include "mcb/robots/planar/resample.h"
#include "mcb/robots/planar/beacon_map_reader.h"

namespace {

// Particles spread around (1 m, 2 m, 0.3 rad) with a 0.2 m / 0.1 rad spread.
mcb::PlanarParticles MakeParticles(Eigen::Index n) {
  mcb::PlanarParticles p(n);
  mcb::Rng rng = mcb::MakeStream(1, 0, mcb::Purpose::kInit);
  for (Eigen::Index i = 0; i < n; ++i) {
    p.x_m[i] = 1.0 + 0.2 * rng.Normal();
    p.y_m[i] = 2.0 + 0.2 * rng.Normal();
    p.heading_rad[i] = 0.3 + 0.1 * rng.Normal();
  }
  return p;
}

void SetCounters(benchmark::State& state, Eigen::Index n, double bytes_per_particle) {
  const double processed = static_cast<double>(state.iterations()) * static_cast<double>(n);
  state.counters["particle_steps_per_s"] = benchmark::Counter(processed, benchmark::Counter::kIsRate);
  state.SetBytesProcessed(static_cast<std::int64_t>(processed * bytes_per_particle));
}

void BM_PredictPlanarOdometry(benchmark::State& state) {
  const Eigen::Index n = state.range(0);
  mcb::PlanarParticles p = MakeParticles(n);
  mcb::MotionScratch scratch;
  scratch.Resize(n);
  mcb::Rng rng = mcb::MakeStream(1, 0, mcb::Purpose::kFilter);
  const mcb::OdometryIncrement inc{0.01, 0.05, -0.005};  // one 10 Hz step of the lab run
  const mcb::OdometryNoise noise;
  mcb::SampleOdometryMotion(inc, noise, p, scratch, rng);  // warm-up: first touch of the scratch pages
  for (auto _ : state) {
    mcb::SampleOdometryMotion(inc, noise, p, scratch, rng);
    benchmark::DoNotOptimize(p.x_m.data());
    benchmark::ClobberMemory();
  }
  SetCounters(state, n, 6 * sizeof(double));  // x, y, heading read and written
}

void BM_PredictPlanarVelocity(benchmark::State& state) {
  const Eigen::Index n = state.range(0);
  mcb::PlanarParticles p = MakeParticles(n);
  mcb::MotionScratch scratch;
  scratch.Resize(n);
  mcb::Rng rng = mcb::MakeStream(1, 0, mcb::Purpose::kFilter);
  const mcb::VelocityNoise noise;
  mcb::SampleVelocityMotion(0.2, 0.1, 0.1, noise, p, scratch, rng);  // warm-up
  for (auto _ : state) {
    mcb::SampleVelocityMotion(0.2, 0.1, 0.1, noise, p, scratch, rng);
    benchmark::DoNotOptimize(p.x_m.data());
    benchmark::ClobberMemory();
  }
  SetCounters(state, n, 6 * sizeof(double));
}

void BM_WeighPlanarBeacons(benchmark::State& state) {
  const Eigen::Index n = state.range(0);
  auto root = mcb::DataRoot::Find("");
  if (!root.ok()) {
    state.SkipWithError(mcb::Describe(root.error()).c_str());
    return;
  }
  auto file = root->ResolveFile("enmt482/planar/beacon_map.csv", "bench");
  if (!file.ok()) {
    state.SkipWithError(mcb::Describe(file.error()).c_str());
    return;
  }
  auto map = mcb::ReadBeaconMap(*file, "beacon_map.csv");
  if (!map.ok() || map->beacons.size() < 2) {
    state.SkipWithError(map.ok() ? "beacon map has fewer than 2 beacons" : mcb::Describe(map.error()).c_str());
    return;
  }
  mcb::PlanarParticles p = MakeParticles(n);
  const Eigen::ArrayXd c = p.heading_rad.cos(), s = p.heading_rad.sin();
  // Two sightings of the first two beacons, about 2 m ahead of the camera.
  const mcb::BeaconSighting sightings[2] = {{map->beacons[0].id, 2.0, 0.3, 0.1},
                                            {map->beacons[1].id, 2.5, -0.4, -0.2}};
  mcb::SensorScratch scratch;
  scratch.Resize(n);
  const mcb::BeaconSensorParams params;
  mcb::WeighSightings(params, *map, mcb::Pose2{}, sightings, 2, c, s, p, scratch);  // warm-up
  for (auto _ : state) {
    p.log_weight.setZero();
    const mcb::SightingCounts counts = mcb::WeighSightings(params, *map, mcb::Pose2{}, sightings, 2, c, s, p, scratch);
    benchmark::DoNotOptimize(counts);
    benchmark::DoNotOptimize(p.log_weight.data());
  }
  SetCounters(state, n, 6 * sizeof(double));  // x, y, cos, sin read; log_weight written (x2 sightings)
}

void BM_Resample(benchmark::State& state, mcb::ResamplingScheme scheme) {
  const Eigen::Index n = state.range(0);
  mcb::PlanarParticles p = MakeParticles(n), out(n);
  out.x_m.setZero();  // first touch outside the timed loop
  out.y_m.setZero();
  out.heading_rad.setZero();
  mcb::Rng init = mcb::MakeStream(1, 0, mcb::Purpose::kInit, 1);
  for (Eigen::Index i = 0; i < n; ++i) p.log_weight[i] = -0.5 * init.Normal() * init.Normal() * 4.0;
  Eigen::ArrayXd weight, cumulative;
  std::vector<int> ancestors;
  mcb::Rng rng = mcb::MakeStream(1, 0, mcb::Purpose::kFilter);
  mcb::NormalizeWeights(p.log_weight, &weight);  // warm-up: size the scratch columns
  mcb::ResampleIndices(scheme, weight, n, rng, &ancestors, &cumulative);
  for (auto _ : state) {
    mcb::NormalizeWeights(p.log_weight, &weight);
    mcb::ResampleIndices(scheme, weight, n, rng, &ancestors, &cumulative);
    for (Eigen::Index i = 0; i < n; ++i) {
      const int a = ancestors[static_cast<std::size_t>(i)];
      out.x_m[i] = p.x_m[a];
      out.y_m[i] = p.y_m[a];
      out.heading_rad[i] = p.heading_rad[a];
    }
    benchmark::DoNotOptimize(out.x_m.data());
    benchmark::ClobberMemory();
  }
  // log_weight, weight, cumulative, ancestors (4 B), 3 columns gathered and written.
  SetCounters(state, n, 3 * sizeof(double) + sizeof(int) + 6 * sizeof(double));
}

void BM_ResampleMultinomialPlanar(benchmark::State& s) { BM_Resample(s, mcb::ResamplingScheme::kMultinomial); }
void BM_ResampleStratifiedPlanar(benchmark::State& s) { BM_Resample(s, mcb::ResamplingScheme::kStratified); }
void BM_ResampleSystematicPlanar(benchmark::State& s) { BM_Resample(s, mcb::ResamplingScheme::kSystematic); }
void BM_ResampleResidualPlanar(benchmark::State& s) { BM_Resample(s, mcb::ResamplingScheme::kResidual); }

#define MCB_PARTICLE_BENCH(fn) \
  BENCHMARK(fn)->RangeMultiplier(10)->Range(100, 1000000)->ArgNames({"particles"})->Unit(benchmark::kMicrosecond)

MCB_PARTICLE_BENCH(BM_PredictPlanarOdometry);
MCB_PARTICLE_BENCH(BM_PredictPlanarVelocity);
MCB_PARTICLE_BENCH(BM_WeighPlanarBeacons);
MCB_PARTICLE_BENCH(BM_ResampleMultinomialPlanar);
MCB_PARTICLE_BENCH(BM_ResampleStratifiedPlanar);
MCB_PARTICLE_BENCH(BM_ResampleSystematicPlanar);
MCB_PARTICLE_BENCH(BM_ResampleResidualPlanar);

}  // namespace
