#pragma once
// The lost rule of each robot (stats/trial_metrics.h: LostRule), in one table, so that every
// trial loop, whatever estimator it runs, judges "lost" and "converged" the same way:
//   rail:   lost when the mean position error over the last 20 steps with truth exceeds 0.1 m;
//           converged from the first step after which the error stays below 0.05 m;
//   planar: the same with 1.0 m and 0.5 m.
#include "mcb/stats/trial_metrics.h"

namespace mcb {

enum class Robot { kRail, kPlanar };

constexpr LostRule RobotLostRule(Robot robot) {
  switch (robot) {
    case Robot::kRail:
      return LostRule{0.1, 20, 0.05};
    case Robot::kPlanar:
      return LostRule{1.0, 20, 0.5};
  }
  return LostRule{};
}

}  // namespace mcb
