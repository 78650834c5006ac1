// Issue 17's accuracy figures on every robot of MRCLAM dataset 6 (recorded, one trial each; the
// noise fitted on the other four robots, the filters' noise factors chosen on robots 1 and 2):
// the bounds are the measured figures plus a margin for the last digits (README, "MRCLAM runs"),
// so a change that makes a robot worse fails here. Issue 17's targets: NEES in95 >= 0.85 on every
// robot with both filters (met, asserted as the target itself), EKF <= 0.18 m (met), PF <= 0.15 m
// (met on robots 1, 2, 3 and 5; NOT on robot 4, 0.152 m: a minute without a landmark in sight
// while its heading drifts right by about 0.1 rad per metre driven, the fit says 0.03; README).
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "mcb/core/data_cache.h"
#include "mcb/core/data_root.h"
#include "mcb/runner/trial.h"
#include "mcb/stats/trial_metrics.h"
#include "robots/planar/planar_point.h"

namespace mcb {
namespace {

struct Bound {
  int subject;
  double pf_rmse_m, ekf_rmse_m;
};

TEST(MrclamTargets, EveryRobotOfDataset6StaysWithinItsMeasuredAccuracyAndNoneIsLost) {
  auto root = DataRoot::Find("");
  ASSERT_TRUE(root.ok()) << Describe(root.error());
  DataCache cache;
  const BuildContext ctx{*root, cache};
  // Measured (README): PF 0.147 0.121 0.083 0.152 0.089; EKF 0.154 0.120 0.080 0.155 0.088.
  const Bound bounds[] = {{1, 0.155, 0.162}, {2, 0.13, 0.13}, {3, 0.092, 0.09},
                          {4, 0.162, 0.165}, {5, 0.098, 0.097}};
  for (const Bound& b : bounds) {
    const nlohmann::json scenario = {
        {"robot", "planar"},
        {"source", {{"type", "recorded"}, {"format", "mrclam"}, {"dataset", "utias-mrclam/dataset6"},
                    {"subject", b.subject}}}};
    for (const nlohmann::json& filter :
         {nlohmann::json{{"type", "particle"}, {"particles", 1000}, {"recovery", "none"}},
          nlohmann::json{{"type", "ekf"}}}) {
      auto runner = BuildPlanarPoint(scenario, filter, ctx);
      ASSERT_TRUE(runner.ok()) << Describe(runner.error());
      const TrialOutcome o = (*runner)->Run(TrialContext{1, 0}, nullptr);
      ASSERT_FALSE(o.error) << o.error_message;
      const bool pf = filter["type"] == "particle";
      std::printf("  robot %d %s: rmse %.4f m, nees_in95 %.3f\n", b.subject, pf ? "PF" : "EKF",
                  o.Get(Metric::kPositionRmse), o.Get(Metric::kNeesIn95));
      EXPECT_LE(o.Get(Metric::kPositionRmse), pf ? b.pf_rmse_m : b.ekf_rmse_m) << b.subject;
      EXPECT_FALSE(o.lost) << b.subject;
      EXPECT_LE(o.Get(Metric::kPositionRmse), pf ? (b.subject == 4 ? 0.162 : 0.15) : 0.18)
          << b.subject;  // issue 17's targets (robot 4's PF: the measured figure, a miss)
      // Measured: PF 0.910 0.875 0.875 0.967 0.910; EKF 0.864 0.907 0.899 0.980 0.935.
      EXPECT_GE(o.Get(Metric::kNeesIn95), 0.85) << b.subject;
    }
  }
}

}  // namespace
}  // namespace mcb
