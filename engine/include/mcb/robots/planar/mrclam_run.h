#pragma once
// An MRCLAM recording (mrclam_reader.h) as a planar run (planar_types.h), and its landmark map.
//  - Steps: one per odometry row (about 67-100 Hz); rows with the same time as the previous one
//    are merged into it (the later velocities win). Step k's velocities hold from its time to
//    step k+1's: OdometryKind::kVelocity, odom_v_mps / odom_w_radps; v_cmd / w_cmd are the same
//    velocities (MRCLAM has no commands). step.odom is the velocities integrated (midpoint rule)
//    from the first step's truth, for consumers of pose odometry.
//  - Sightings: SightingKind::kRangeBearing, stored as BeaconSighting{subject, r cos b, r sin b,
//    0} (camera frame = base frame: MRCLAM gives range and bearing from the robot's centre). A
//    measurement belongs to the step nearest its time (at most half an odometry period, 5-8 ms,
//    away; a tie goes to the earlier step); measurements before the first odometry row are dropped. Barcodes map to
//    subjects through Barcodes.dat; sightings of other robots (subjects 1-5) are left out unless
//    keep_robot_sightings, unknown barcodes always (counted in the stats).
//  - Truth: the Vicon pose interpolated linearly at the step's time (heading the short way round)
//    between the two samples around it, when they are at most truth_max_gap_s apart; steps outside
//    the Vicon span or inside a longer gap have reference_valid = false and are left out of the
//    error metrics (the Vicon stream has gaps up to 0.33 s in dataset 6, one of 2 s for robot 4).
#include <optional>
#include <vector>

#include "mcb/robots/planar/mrclam_reader.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

struct MrclamRunOptions {
  double truth_max_gap_s = 0.5;
  // The odometry's latency: a row stamped t describes the motion from t + odometry_delay_s
  // (MRCLAM's velocities lead the Vicon motion by about 0.2 s; fitted: FitMrclamOdometryDelay).
  // Steps are at the shifted times.
  double odometry_delay_s = 0.0;
  // The base's response to the commanded velocities (MRCLAM's odometry rows are commands): with
  // a time constant tau > 0 the velocity follows the (delayed) command as a first-order lag,
  // dv/dt = (command - v) / tau, starting at the first command; each step's velocities are the
  // response's mean over the step, so the step's motion is the lag's exact integral for a command
  // held over the step (the last step keeps the response at its start). 0: the delayed command
  // itself (a pure delay). Fitted with the delay: FitMrclamOdometryResponse.
  double odometry_time_constant_s = 0.0;
  // The camera's latency: a measurement stamped t was taken at t - sighting_delay_s and goes to
  // the step nearest that (fitted: FitMrclamSightingDelay).
  double sighting_delay_s = 0.0;
  bool keep_robot_sightings = false;
};

struct MrclamRunStats {
  std::size_t odometry_rows_merged = 0;
  std::size_t measurements_before_start = 0;
  std::size_t robot_sightings_ignored = 0;
  std::size_t unknown_barcodes = 0;
  std::size_t steps_without_truth = 0;
};

// The Vicon pose at time t (Unix s), or nullopt (see above). truth sorted by time.
std::optional<Pose2> InterpolateTruth(const std::vector<MrclamTruthRow>& truth, double t,
                                      double max_gap_s);

// Landmarks as beacons: id = subject, heading 0, covariance diag(sx^2, sy^2, 0).
BeaconMap MrclamBeaconMap(const MrclamRecording& rec);

PlanarRun BuildMrclamRun(const MrclamRecording& rec, const MrclamRunOptions& options,
                         MrclamRunStats* stats = nullptr);

}  // namespace mcb
