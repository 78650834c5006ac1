#pragma once
// The odometry increment between two poses as rot1, trans, rot2 (Thrun, Burgard & Fox,
// Probabilistic Robotics, 5.4 and Table 5.6): turn by rot1, drive trans, turn by rot2. A step
// whose direction of travel is more than pi/2 from the heading is a reverse move: rot1 is turned
// by pi and trans < 0, so that rot1 stays small (Thrun's form would otherwise see a half turn).
//
// Two decompositions, which differ only for a turn in place:
//  - DecomposeOdometry (the filters, and the simulator drawing a reading from the truth's step):
//    a step shorter than 1e-9 m is a turn in place with rot1 = 0, trans = 0, rot2 = the heading
//    change; any longer step keeps its direction;
//  - DecomposeRelativeMotion (the noise fit's regressors and the simulated truth's odometry
//    path): a step shorter than kTurnInPlaceM = 5 mm is a turn in place with rot1 = 0, trans =
//    its forward part x (its sideways part is dropped) and rot2 = the heading change. The
//    simulator does not use it for the reading: the simulated truth's short steps do move
//    sideways where the map-frame correction changes (SmoothTruthPath, planar_simulator.h), and
//    the recorded odometry's short steps in a turn are sideways too (all 35 of the lab run's
//    under 5 mm that turn more than 0.02 rad: its point is 0.12 m from the turning axis), so a
//    reading that dropped that part would move less than the truth while the filters, which keep
//    it, claim no error for it (planar_odometry_consistency_test.cpp).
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
