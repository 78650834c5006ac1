#pragma once
// A simulated 2-D laser scanner in an occupancy grid (the aligned lab map). The true range of a
// beam is found by exact grid traversal (robots/planar/grid_ray.h, Amanatides and Woo 1987): the
// distance at which the beam enters the first occupied cell; unknown cells do not stop a beam
// (they are where the map has no information, not walls). A beam that meets nothing within
// max_range_m has no return and reads max_range_m.
//
// The reading is drawn from the beam model's mixture (Thrun, Burgard and Fox, Probabilistic
// Robotics, section 6.3, eqs. 6.4-6.12), the weights normalised by their sum:
//   hit   (z_hit):   N(true range, sigma_hit_m^2), clamped to [0, max_range_m];
//   short (z_short): exponential with rate lambda_short_per_m, truncated to [0, true range];
//   max   (z_max):   max_range_m (a missed return);
//   rand  (z_rand):  uniform on [0, max_range_m).
// Draws: each beam uses the four words of one Philox4x64 block keyed by (job seed, trial) with
// counter (beam, scan, Purpose::kLaser, 0): a reading is a pure function of (seed, trial, scan,
// beam), whatever else a trial draws and whichever thread runs it.
//
// Geometry: the laser sits at the base origin looking along the heading; beam i of n points at
// -fov/2 + (i + 0.5) fov / n from the heading (anticlockwise). Units m, rad, Hz; frame: map.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "mcb/robots/planar/occupancy_grid.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

// Defaults: a TurtleBot-class 360-degree lidar (ROBOTIS LDS-01 datasheet: 360 beams, 3.5 m,
// 5 Hz, about 15 mm accuracy) and ROS amcl's beam-model mixture weights and lambda_short
// (z_hit 0.95, z_short 0.1, z_max 0.05, z_rand 0.05, lambda_short 0.1). laser_spec.h reads them.
struct LaserParams {
  int beams = 360;
  double fov_rad = 6.283185307179586;
  double max_range_m = 3.5;
  double rate_hz = 5.0;
  double sigma_hit_m = 0.015;
  double z_hit = 0.95, z_short = 0.1, z_max = 0.05, z_rand = 0.05;
  double lambda_short_per_m = 0.1;
};

class LaserSimulator {
 public:
  // Precondition: params valid (laser_spec.h checks a spec's), world non-null.
  LaserSimulator(std::shared_ptr<const OccupancyGrid> world, LaserParams params);

  const LaserParams& params() const { return params_; }
  const OccupancyGrid& world() const { return *world_; }
  // Beam angles in the base frame, params().beams of them.
  std::span<const double> beam_angles_rad() const { return angles_; }

  // Distance from `sensor` (map frame) along heading + angle to the first occupied cell, or
  // max_range_m when there is none within it (0 when the sensor is inside an occupied cell).
  double TrueRange(const Pose2& sensor, double angle_rad) const;

  // One scan from `sensor` into ranges[0..beams): allocation-free.
  void Scan(const Pose2& sensor, std::uint64_t seed, std::uint64_t trial, std::uint32_t scan,
            std::span<double> ranges) const;

 private:
  std::shared_ptr<const OccupancyGrid> world_;
  LaserParams params_;
  std::vector<double> angles_;
  double w_hit_, w_short_, w_max_;  // cumulative normalised weights
};

}  // namespace mcb
