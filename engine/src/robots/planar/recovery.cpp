// Augmented MCL averages: Thrun, Burgard & Fox, Probabilistic Robotics (2005), Table 8.3.
// Sensor resetting: Lenser & Veloso, "Sensor resetting localization for poorly modelled mobile
// robots", ICRA 2000.
#include "mcb/robots/planar/recovery.h"

#include <algorithm>
#include <cmath>

namespace mcb {

double LikelihoodAverages::Update(double w_avg, double alpha_slow, double alpha_fast, double cap) {
  if (w_slow_ == 0.0 && w_fast_ == 0.0) {
    // First measurement: start both averages at it (Table 8.3 starts at 0, which makes the
    // first steps' ratio meaningless).
    w_slow_ = w_avg;
    w_fast_ = w_avg;
    return 0.0;
  }
  w_slow_ += alpha_slow * (w_avg - w_slow_);
  w_fast_ += alpha_fast * (w_avg - w_fast_);
  if (!(w_slow_ > 0.0)) return 0.0;
  return std::clamp(1.0 - w_fast_ / w_slow_, 0.0, cap);
}

Pose2 PoseFromSighting(const Beacon& beacon, const BeaconSighting& z, const Pose2& camera_in_base,
                       double bearing_sigma_rad, double range_sigma_m, Rng& rng) {
  // Camera pose in the map: beacon (+) inverse(sighting).
  const Pose2 sighting{z.x_m, z.y_m, z.heading_rad};
  const Pose2 camera = Compose(beacon.pose, Inverse(sighting));
  const double range = std::hypot(z.x_m, z.y_m) + range_sigma_m * rng.Normal();
  const double bearing = std::atan2(z.y_m, z.x_m);
  // Direction camera -> beacon in the map, turned by the noise.
  const double psi = camera.heading_rad + bearing + bearing_sigma_rad * rng.Normal();
  const Pose2 turned{beacon.pose.x_m - range * std::cos(psi), beacon.pose.y_m - range * std::sin(psi),
                     WrapAngle(psi - bearing)};
  return Compose(turned, Inverse(camera_in_base));
}

Pose2 PoseFromRangeBearing(const Beacon& beacon, const BeaconSighting& z,
                           const Pose2& camera_in_base, double range_sigma_m, Rng& rng) {
  const double range = std::hypot(z.x_m, z.y_m) + range_sigma_m * rng.Normal();
  const double bearing = std::atan2(z.y_m, z.x_m);
  const double heading = rng.Uniform(-3.141592653589793, 3.141592653589793);
  const Pose2 camera{beacon.pose.x_m - range * std::cos(heading + bearing),
                     beacon.pose.y_m - range * std::sin(heading + bearing), heading};
  return Compose(camera, Inverse(camera_in_base));
}

}  // namespace mcb
