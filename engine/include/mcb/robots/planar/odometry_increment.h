#pragma once
// The odometry increment between two poses as rot1, trans, rot2 (Thrun, Burgard & Fox,
// Probabilistic Robotics, 5.4 and Table 5.6): turn by rot1, drive trans, turn by rot2. A step
// whose direction of travel is more than pi/2 from the heading is a reverse move: rot1 is turned
// by pi and trans < 0, so that rot1 stays small (Thrun's form would otherwise see a half turn).
//
// Two decompositions, which differ only for a turn in place:
//  - DecomposeOdometry (the filters): a step shorter than 1e-9 m is a turn in place with
//    rot1 = 0, trans = 0, rot2 = the heading change;
//  - DecomposeRelativeMotion (the noise fit and the simulator): a step shorter than
//    kTurnInPlaceM = 5 mm is a turn in place with rot1 = 0, trans = its forward part x (its
//    sideways part is dropped) and rot2 = the heading change: the direction of a near-zero step
//    is noise. The simulated truth obeys the same rule (SmoothTruthPath, planar_simulator.h: a
//    short step of the truth has no sideways part), so the simulated odometry drops nothing.
// Units m, rad; angles wrapped into [-pi, pi).
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

struct OdometryIncrement {
  double rot1_rad = 0.0, trans_m = 0.0, rot2_rad = 0.0;
};

// From pose `from` to pose `to`, both in one fixed frame (the increment is frame invariant).
OdometryIncrement DecomposeOdometry(const Pose2& from, const Pose2& to);

// The noiseless motion of a single pose by `inc` (the inverse of DecomposeOdometry).
Pose2 ApplyIncrement(const Pose2& pose, const OdometryIncrement& inc);

inline constexpr double kTurnInPlaceM = 5e-3;
// From the relative pose `increment` (the pose of step k seen from step k - 1).
OdometryIncrement DecomposeRelativeMotion(const Pose2& increment);
// Its inverse: the relative pose of an increment.
Pose2 RecomposeRelativeMotion(const OdometryIncrement& u);

}  // namespace mcb
