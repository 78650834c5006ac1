// Odometry increments: Thrun, Burgard & Fox, Probabilistic Robotics (2005), 5.4 and Table 5.6,
// with a reverse-motion flip and the turn-in-place rule of odometry_increment.h.
#include "mcb/robots/planar/odometry_increment.h"

#include <cmath>
#include <numbers>

#include "mcb/core/angle.h"

namespace mcb {

namespace {
constexpr double kPi = std::numbers::pi;
}  // namespace

OdometryIncrement DecomposeOdometry(const Pose2& from, const Pose2& to) {
  OdometryIncrement inc;
  const double dx = to.x_m - from.x_m, dy = to.y_m - from.y_m;
  const double trans = std::hypot(dx, dy);
  const double dtheta = AngleDiff(to.heading_rad, from.heading_rad);
  if (trans < 1e-9) {
    inc.rot2_rad = dtheta;
    return inc;
  }
  double rot1 = AngleDiff(std::atan2(dy, dx), from.heading_rad);
  double signed_trans = trans;
  if (std::abs(rot1) > kPi / 2) {  // reverse motion
    rot1 = WrapAngle(rot1 - kPi);
    signed_trans = -trans;
  }
  inc.rot1_rad = rot1;
  inc.trans_m = signed_trans;
  inc.rot2_rad = AngleDiff(dtheta, rot1);
  return inc;
}

Pose2 ApplyIncrement(const Pose2& pose, const OdometryIncrement& inc) {
  const double h1 = pose.heading_rad + inc.rot1_rad;
  return {pose.x_m + inc.trans_m * std::cos(h1), pose.y_m + inc.trans_m * std::sin(h1),
          WrapAngle(h1 + inc.rot2_rad)};
}

Pose2 RecomposeRelativeMotion(const OdometryIncrement& u) {
  return {u.trans_m * std::cos(u.rot1_rad), u.trans_m * std::sin(u.rot1_rad),
          WrapAngle(u.rot1_rad + u.rot2_rad)};
}

}  // namespace mcb
