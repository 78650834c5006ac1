#pragma once
// Vocabulary of the planar robot: SE(2) poses, beacon sightings and maps, and one run of steps
// (recorded or simulated). Frames: map (world), base (robot), camera (x forward, y left,
// theta anticlockwise), odom (the odometry's own frame, brought into the map frame on load).
// Units: m, rad, s. Angles are wrapped into [-pi, pi).
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "mcb/core/angle.h"

namespace mcb {

// What a run's odometry and sightings are (planar_estimator.h passes them on as they are):
// odometry as a pose (ENMT482) or as measured velocities (MRCLAM); sightings as a full relative
// pose (ENMT482 camera) or as range and bearing only (MRCLAM).
enum class OdometryKind { kPose, kVelocity };
enum class SightingKind { kPose, kRangeBearing };

struct Pose2 {
  double x_m = 0.0, y_m = 0.0, heading_rad = 0.0;
};

// a (+) b: b expressed in frame a, mapped into a's parent frame.
inline Pose2 Compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.heading_rad), s = std::sin(a.heading_rad);
  return {a.x_m + c * b.x_m - s * b.y_m, a.y_m + s * b.x_m + c * b.y_m,
          WrapAngle(a.heading_rad + b.heading_rad)};
}
inline Pose2 Inverse(const Pose2& a) {
  const double c = std::cos(a.heading_rad), s = std::sin(a.heading_rad);
  return {-c * a.x_m - s * a.y_m, s * a.x_m - c * a.y_m, WrapAngle(-a.heading_rad)};
}
// The pose of b seen from a: Inverse(a) (+) b.
inline Pose2 Between(const Pose2& a, const Pose2& b) { return Compose(Inverse(a), b); }

// A beacon seen by the camera: its pose in the camera frame.
struct BeaconSighting {
  int id = -1;
  double x_m = 0.0, y_m = 0.0, heading_rad = 0.0;
};

struct Beacon {
  int id = -1;
  Pose2 pose;                                     // map frame
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // of (x, y, theta)
};

struct BeaconMap {
  std::vector<Beacon> beacons;  // sorted by id
  const Beacon* Find(int id) const {
    for (const auto& b : beacons)
      if (b.id == id) return &b;
    return nullptr;
  }
};

// One step of a run: rows of data.csv with the same time form one step.
struct PlanarStep {
  double time_s = 0.0;            // since the run's first step
  double v_cmd_mps = 0.0;         // velocity_command
  double w_cmd_radps = 0.0;       // rotation_command
  Pose2 reference;                // SLAM pose (recorded) or simulated truth, map frame
  bool reference_valid = false;   // false where the reference is excluded (see the reader)
  Pose2 odom;                     // odometry pose brought into the map frame
  // Velocity odometry (run.odometry_kind == kVelocity): measured speeds from this step to the
  // next; NaN for pose odometry.
  double odom_v_mps = std::numeric_limits<double>::quiet_NaN();
  double odom_w_radps = std::numeric_limits<double>::quiet_NaN();
  std::uint32_t first_sighting = 0;  // index into PlanarRun::sightings
  std::uint32_t sighting_count = 0;
};

struct PlanarRun {
  OdometryKind odometry_kind = OdometryKind::kPose;
  // kRangeBearing: each BeaconSighting holds r cos(b), r sin(b) and heading 0 (no orientation).
  SightingKind sighting_kind = SightingKind::kPose;
  std::vector<PlanarStep> steps;
  std::vector<BeaconSighting> sightings;
  // How the reference was cleaned (recorded runs): counts per rule, for reports.
  std::uint64_t reference_jumps_excluded = 0;    // the 2 m rule
  std::uint64_t reference_glitches_excluded = 0; // other rules (heading/position vs odometry)
  std::string reference_rule;                    // one-line description of the rules used
  // The reference's own error (recorded SLAM reference: robots/planar/reference_scatter.h), of
  // (x, y, heading); reference_error_known false where the reference is exact (simulated truth,
  // motion capture), and then no reference-corrected NEES is reported.
  bool reference_error_known = false;
  Eigen::Matrix3d reference_covariance = Eigen::Matrix3d::Zero();
};

}  // namespace mcb
