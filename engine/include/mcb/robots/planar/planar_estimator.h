#pragma once
// The planar robot's estimator interface: what an estimator is given at creation (the scenario)
// and per step (commands, odometry, sightings), and what it returns (estimator/belief.h). The
// built-in particle filter and EKF implement it, and so does every planar plugin (through
// engine/plugin/), so one trial loop (robots/planar/planar_trial.cpp) runs them all.
//
// The interface carries both kinds of planar data without special cases: odometry as a pose
// (ENMT482: wheel + gyro EKF pose, brought into the map frame) or as measured velocities (UTIAS
// MRCLAM), sightings as a full relative pose (ENMT482 camera) or range and bearing only (MRCLAM).
// Frames: map (world), base (x forward, y left), camera (x forward, y left, heading
// anticlockwise). Units: m, s, rad; angles wrapped into [-pi, pi).
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "mcb/estimator/belief.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

class OccupancyGrid;  // robots/planar/occupancy_grid.h
struct FreeSpace;     // robots/planar/particle_filter.h
struct MrclamNoiseFit;  // robots/planar/mrclam_noise_fit.h

// OdometryKind, SightingKind: planar_types.h.

// One sighting as an estimator sees it. kPose: the beacon's pose in the camera frame (x_m,
// y_m, heading_rad) and the range/bearing derived from it; kRangeBearing: range and bearing
// from the camera origin only (x_m, y_m, heading_rad are NaN).
struct PlanarSightingInput {
  int id = -1;
  SightingKind kind = SightingKind::kPose;
  double x_m = 0.0, y_m = 0.0, heading_rad = 0.0;
  double range_m = 0.0, bearing_rad = 0.0;
};

// What an estimator is given per step. Never the reference pose.
struct PlanarStepInput {
  std::uint64_t index = 0;
  double time_s = 0.0;
  double dt_s = 0.0;  // since the previous step; 0 at step 0
  double v_cmd_mps = 0.0, w_cmd_radps = 0.0;
  OdometryKind odometry = OdometryKind::kPose;
  Pose2 odom;  // kPose: the odometry's pose in the map frame (it drifts)
  double odom_v_mps = std::numeric_limits<double>::quiet_NaN();    // kVelocity
  double odom_w_radps = std::numeric_limits<double>::quiet_NaN();  // kVelocity
  const PlanarSightingInput* sightings = nullptr;
  std::uint32_t sighting_count = 0;
  // The same step in the recorded/simulated run's own form, for the built-in filters (which
  // work on PlanarStep / BeaconSighting directly); null for sources without it.
  const PlanarStep* raw_step = nullptr;
  const BeaconSighting* raw_sightings = nullptr;
  // A simulated laser scan taken at this step (PlanarScenarioInfo::laser_angles_rad.size()
  // ranges, m), or null: only when the trial runner was asked for scans (planar_trial.h).
  const double* laser_ranges = nullptr;
};

// What an estimator may use at creation. Pointers stay valid for the estimator's life.
struct PlanarScenarioInfo {
  const BeaconMap* beacons = nullptr;
  Pose2 camera_in_base;
  const OccupancyGrid* grid = nullptr;   // null when the scenario has no map
  const FreeSpace* free_space = nullptr; // where a global initialisation may put particles
  Pose2 init_pose;                       // the prior: the first step's reference pose...
  std::array<double, 3> init_sigma{0.1, 0.1, 0.05};  // ...and its sigmas (m, m, rad)
  // What the run's steps carry (the same on every step).
  OdometryKind odometry = OdometryKind::kPose;
  SightingKind sightings = SightingKind::kPose;
  // The noise the source fitted from its recording (MRCLAM), or null; built-in filters use it
  // when their fitted_noise field is true.
  const MrclamNoiseFit* fitted_noise = nullptr;
  // The simulated laser's beams (base frame), its max range and scan rate, when the trial gives
  // scans.
  std::span<const double> laser_angles_rad;
  double laser_max_range_m = 0.0;
  double laser_rate_hz = 0.0;
};

class PlanarEstimator {
 public:
  virtual ~PlanarEstimator() = default;
  // Step 0 included (dt_s = 0). Writes the belief after this step's measurements.
  virtual StepStatus Step(const PlanarStepInput& in, Belief* out) = 0;
};

// Makes the estimator of one trial (built-in filters: filters/planar_*_estimator.h; plugins:
// engine/plugin/). Called once per trial, possibly from several threads at once.
using PlanarEstimatorFactory = std::function<MadeEstimator<PlanarEstimator>(
    const PlanarScenarioInfo&, const EstimatorStreams&)>;

// Makes the factory of one sweep point from its parameter values (a plugin's, in table order:
// plugin/plugin_factories.h). Kept in FilterInfo::make_estimator for plugin filters.
using PlanarEstimatorMaker = std::function<PlanarEstimatorFactory(std::vector<double> params)>;

}  // namespace mcb
