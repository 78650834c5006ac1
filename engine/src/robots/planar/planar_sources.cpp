// The recorded planar run as a PlanarSource: the same run in every trial, or a per-trial variant
// (sightings dropped with the kData stream, false odometry jumps).
#include <utility>

#include "mcb/robots/planar/planar_crlb.h"
#include "robots/planar/planar_sources.h"

namespace mcb {
namespace {

class RecordedPlanarSource final : public PlanarSource {
 public:
  RecordedPlanarSource(std::shared_ptr<const PlanarRun> run, std::shared_ptr<const BeaconMap> beacons,
                       std::shared_ptr<const OccupancyGrid> grid, Pose2 camera_in_base,
                       RecordedVariant variant)
      : beacons_(std::move(beacons)),
        grid_(std::move(grid)),
        camera_in_base_(camera_in_base),
        variant_(std::move(variant)) {
    if (variant_.events.empty()) {
      run_ = std::move(run);
    } else {  // events are the same in every trial: apply them once
      auto copy = std::make_shared<PlanarRun>(*run);
      for (const auto& e : variant_.events) ApplyOdometryJump(e, copy.get());
      run_ = std::move(copy);
    }
  }

  std::shared_ptr<const PlanarRun> Generate(std::uint64_t seed, std::uint64_t trial) const override {
    if (!(variant_.keep_sightings < 1.0)) return run_;
    Rng rng = MakeStream(seed, trial, Purpose::kData);
    auto out = std::make_shared<PlanarRun>(*run_);
    out->sightings.clear();
    for (auto& step : out->steps) {
      const std::uint32_t first = step.first_sighting, count = step.sighting_count;
      step.first_sighting = static_cast<std::uint32_t>(out->sightings.size());
      step.sighting_count = 0;
      for (std::uint32_t i = 0; i < count; ++i) {
        if (rng.Uniform() < variant_.keep_sightings) {
          out->sightings.push_back(run_->sightings[first + i]);
          ++step.sighting_count;
        }
      }
    }
    return out;
  }
  const BeaconMap& beacons() const override { return *beacons_; }
  const OccupancyGrid* grid() const override { return grid_.get(); }
  Pose2 camera_in_base() const override { return camera_in_base_; }
  bool has_truth() const override { return true; }

 private:
  std::shared_ptr<const PlanarRun> run_;
  std::shared_ptr<const BeaconMap> beacons_;
  std::shared_ptr<const OccupancyGrid> grid_;
  Pose2 camera_in_base_;
  RecordedVariant variant_;
};

class SimulatedPlanarSource final : public PlanarSource {
 public:
  SimulatedPlanarSource(std::shared_ptr<const PlanarSimulator> sim,
                        std::shared_ptr<const BeaconMap> beacons,
                        std::shared_ptr<const OccupancyGrid> grid)
      : sim_(std::move(sim)), beacons_(std::move(beacons)), grid_(std::move(grid)) {}

  std::shared_ptr<const PlanarRun> Generate(std::uint64_t seed, std::uint64_t trial) const override {
    Rng world = MakeStream(seed, trial, Purpose::kWorld);
    return std::make_shared<const PlanarRun>(sim_->Generate(world));
  }
  const BeaconMap& beacons() const override { return *beacons_; }
  const OccupancyGrid* grid() const override { return grid_.get(); }
  Pose2 camera_in_base() const override { return sim_->camera_in_base(); }
  bool has_truth() const override { return true; }
  std::vector<StepBound> Bound(const PlanarRun& run) const override {
    return PlanarSimulatorBound(run, sim_->beacons(), sim_->model(), sim_->camera_in_base(),
                                sim_->FirstKidnapStep());
  }

 private:
  std::shared_ptr<const PlanarSimulator> sim_;
  std::shared_ptr<const BeaconMap> beacons_;
  std::shared_ptr<const OccupancyGrid> grid_;
};

}  // namespace

std::shared_ptr<const PlanarSource> MakeRecordedPlanarSource(
    std::shared_ptr<const PlanarRun> run, std::shared_ptr<const BeaconMap> beacons,
    std::shared_ptr<const OccupancyGrid> grid, Pose2 camera_in_base, RecordedVariant variant) {
  return std::make_shared<RecordedPlanarSource>(std::move(run), std::move(beacons), std::move(grid),
                                                camera_in_base, std::move(variant));
}

std::shared_ptr<const PlanarSource> MakeSimulatedPlanarSource(
    std::shared_ptr<const PlanarSimulator> simulator, std::shared_ptr<const BeaconMap> beacons,
    std::shared_ptr<const OccupancyGrid> grid) {
  return std::make_shared<SimulatedPlanarSource>(std::move(simulator), std::move(beacons),
                                                 std::move(grid));
}

}  // namespace mcb
