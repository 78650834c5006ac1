#pragma once
// Estimates the camera's pose in the robot's base frame from a recorded run: for every sighting at
// a step with a valid reference, the beacon's map pose predicted through the unknown offset c,
//   b_pred = reference (+) c (+) z        (z: the sighting, camera frame),
// should equal the beacon's pose in the map. c = (x, y, theta) minimises the Huber-robust sum of
// squared map-frame residuals (x, y, and theta scaled by heading_weight_m_per_rad), by
// Gauss-Newton with iteratively reweighted least squares. Sightings of beacons not in the map are
// skipped and counted.
//
// The result carries residual statistics (after the fit, and with c = 0 for comparison) in the
// camera frame as range/bearing/orientation errors, for reports. With fewer than 3 usable
// sightings the fit is not attempted: `sightings_used` says so and the offset stays 0.
#include <cstddef>

#include "mcb/robots/planar/planar_types.h"

namespace mcb {

struct CameraOffsetOptions {
  double heading_weight_m_per_rad = 0.3;  // how much a radian of orientation residual weighs
  bool use_orientation = true;            // include the beacon orientation residual
  double huber_m = 0.2;                   // Huber threshold on the weighted residual norm
  int max_iterations = 50;
};

// Residuals of the sightings (observed - predicted) in the camera frame.
struct SightingResidualStats {
  std::size_t n = 0;
  double range_mean_m = 0.0, range_rms_m = 0.0, range_robust_sigma_m = 0.0;  // MAD * 1.4826
  double bearing_mean_rad = 0.0, bearing_rms_rad = 0.0, bearing_robust_sigma_rad = 0.0;
  double orientation_mean_rad = 0.0, orientation_rms_rad = 0.0, orientation_robust_sigma_rad = 0.0;
  double map_position_rms_m = 0.0;  // |b_pred - b| over x, y
};

struct CameraOffsetFit {
  Pose2 camera_in_base;
  std::size_t sightings_used = 0;
  std::size_t sightings_unknown_beacon = 0;
  std::size_t inliers = 0;  // weight 1 in the last Huber pass
  int iterations = 0;
  bool converged = false;
  SightingResidualStats fitted;      // with camera_in_base
  SightingResidualStats zero_offset; // with the identity offset
};

// Camera-frame residuals of every usable sighting for a given offset.
SightingResidualStats SightingResiduals(const PlanarRun& run, const BeaconMap& map,
                                        const Pose2& camera_in_base);

CameraOffsetFit EstimateCameraOffset(const PlanarRun& run, const BeaconMap& map,
                                     const CameraOffsetOptions& options = {});

}  // namespace mcb
