#pragma once
// The odometry increment between two poses as rot1, trans, rot2 (Thrun, Burgard & Fox,
// Probabilistic Robotics, 5.4 and Table 5.6): turn by rot1, drive trans, turn by rot2. A step
// whose direction of travel is more than pi/2 from the heading is a reverse move: rot1 is turned
// by pi and trans < 0, so that rot1 stays small (Thrun's form would otherwise see a half turn).
//
// One decomposition, used everywhere (the filters, the simulator drawing a reading from the
// truth's step, the noise fit's regressors and the Cramér-Rao bound): a step shorter than 1e-9 m
// is a turn in place with rot1 = 0, trans = 0, rot2 = the heading change; any longer step keeps
// its direction, however short. The recorded odometry's short steps in a turn do move sideways
// (all 35 of the lab run's under 5 mm that turn more than 0.02 rad: its point is 0.12 m from the
// turning axis), so a rule that dropped that part below some length (the 5 mm turn-in-place
// rule this replaced) would fit and draw a motion the filters do not apply
// (planar_odometry_consistency_test.cpp, PlanarNoiseFit.RecoversTheOdometryNoiseOfShortTurningSteps).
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

// The relative pose of an increment (ApplyIncrement from the origin).
Pose2 RecomposeRelativeMotion(const OdometryIncrement& u);

}  // namespace mcb
