#pragma once
// Where a planar trial's run comes from: the recorded log (the same run in every trial) or the
// simulator (a new run per trial, drawn from the world stream keyed by (seed, trial), so every
// sweep point sees the same simulated world for trial k).
#include <cstdint>
#include <memory>
#include <vector>

#include "mcb/robots/planar/planar_types.h"
#include "mcb/stats/pcrlb.h"

namespace mcb {

class OccupancyGrid;  // robots/planar/occupancy_grid.h
struct MrclamNoiseFit;  // robots/planar/mrclam_noise_fit.h
class LaserSimulator;  // robots/planar/laser_simulator.h
class DistanceField;   // robots/planar/likelihood_field.h

class PlanarSource {
 public:
  virtual ~PlanarSource() = default;
  // The run of trial `trial`. Thread-safe, pure in (seed, trial).
  virtual std::shared_ptr<const PlanarRun> Generate(std::uint64_t seed,
                                                    std::uint64_t trial) const = 0;
  virtual const BeaconMap& beacons() const = 0;
  // The lab's occupancy grid when the scenario has one (global init samples its free space).
  virtual const OccupancyGrid* grid() const = 0;
  // Camera pose in the base frame (estimated from the recorded run, or the simulator's truth).
  virtual Pose2 camera_in_base() const = 0;
  virtual bool has_truth() const = 0;
  // The noise fitted from the recording for the built-in filters (MRCLAM sources), else null.
  virtual const MrclamNoiseFit* fitted_noise() const { return nullptr; }
  // The posterior Cramer-Rao bound along `run` (a run this source generated), one entry per
  // step (robots/planar/planar_crlb.h); empty for a recorded run (there is no model to bound).
  virtual std::vector<StepBound> Bound(const PlanarRun& /*run*/) const { return {}; }
  // The simulated laser when the source has one (`"laser": {...}`), else null. Scans are drawn
  // on demand from the truth of a generated run (laser_simulator.h), not stored in the run.
  virtual const LaserSimulator* laser() const { return nullptr; }
  // With a laser: the distance field of its map (computed once per map and job), for the
  // particle filter's likelihood-field model; else null.
  virtual std::shared_ptr<const DistanceField> distance_field() const { return nullptr; }
};

}  // namespace mcb
