#pragma once
// The two PlanarSource implementations (private to the engine; BuildPlanarSource makes them):
// the recorded run (optionally perturbed per trial) and the simulator.
#include <cstdint>
#include <memory>
#include <vector>

#include "mcb/robots/planar/occupancy_grid.h"
#include "mcb/robots/planar/planar_simulator.h"
#include "mcb/robots/planar/planar_source.h"

namespace mcb {

// Per-trial variants of a recorded run, to check that filter defaults hold up beyond one file.
struct RecordedVariant {
  double keep_sightings = 1.0;      // each sighting kept with this probability (kData stream)
  std::vector<PlanarEvent> events;  // odometry_jump only (a recorded truth cannot be kidnapped)
};

std::shared_ptr<const PlanarSource> MakeRecordedPlanarSource(
    std::shared_ptr<const PlanarRun> run, std::shared_ptr<const BeaconMap> beacons,
    std::shared_ptr<const OccupancyGrid> grid, Pose2 camera_in_base, RecordedVariant variant);

std::shared_ptr<const PlanarSource> MakeSimulatedPlanarSource(
    std::shared_ptr<const PlanarSimulator> simulator, std::shared_ptr<const BeaconMap> beacons,
    std::shared_ptr<const OccupancyGrid> grid);

}  // namespace mcb
