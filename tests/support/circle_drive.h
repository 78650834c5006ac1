#pragma once
// The particle-filter tests' test drive: a robot on the unit circle between four beacons (3 m out,
// on the axes), seeing three of them every step, with the sightings' heading 0.3 rad off every
// few steps so that some steps temper or recover.
#include <cmath>
#include <cstddef>

#include "mcb/robots/planar/particle_filter.h"

namespace mcb::testing {

inline BeaconMap CircleBeacons() {
  BeaconMap map;
  map.beacons.push_back({0, {3.0, 0.0, 0.0}, Eigen::Matrix3d::Zero()});
  map.beacons.push_back({1, {0.0, 3.0, 1.0}, Eigen::Matrix3d::Zero()});
  map.beacons.push_back({2, {-3.0, 0.0, 2.0}, Eigen::Matrix3d::Zero()});
  map.beacons.push_back({3, {0.0, -3.0, -1.0}, Eigen::Matrix3d::Zero()});
  return map;
}

// Step k of the drive (k = 0 is the start, facing along the circle).
inline PlanarStep CircleStep(int k) {
  const double a = 0.05 * k;
  PlanarStep step;
  step.time_s = 0.1 * k;
  step.odom = {std::cos(a), std::sin(a), a + 1.5707963};
  return step;
}

// Step k's three sightings (beacons k, k+1, k+2 mod 4) in the robot frame (camera at the base),
// seen with a heading 0.3 rad off when k is a multiple of `off_every`.
inline void CircleSightings(const BeaconMap& map, const PlanarStep& step, int k, int off_every,
                            BeaconSighting out[3]) {
  for (int b = 0; b < 3; ++b) {
    const Beacon& beacon = map.beacons[static_cast<std::size_t>((k + b) % 4)];
    const double dx = beacon.pose.x_m - step.odom.x_m, dy = beacon.pose.y_m - step.odom.y_m;
    const double h = step.odom.heading_rad + (k % off_every == 0 ? 0.3 : 0.0);
    out[b] = {beacon.id, std::cos(h) * dx + std::sin(h) * dy, -std::sin(h) * dx + std::cos(h) * dy,
              beacon.pose.heading_rad - h};
  }
}

}  // namespace mcb::testing
