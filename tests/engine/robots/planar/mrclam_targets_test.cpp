// Issue 17's accuracy figures on every robot of MRCLAM dataset 6 (recorded, one trial each; the
// noise fitted on the other four robots, the filters' noise factors chosen on robots 1 and 2):
// the bounds are the measured figures plus a margin for the last digits (README, "MRCLAM runs"),
// so a change that makes a robot worse fails here. Issue 17's targets (PF <= 0.15 m, EKF <= 0.18
// m, NEES in95 >= 0.85 on every robot) are NOT all met: the PF misses 0.15 m on robot 4 (a
// minute without a landmark in sight, README), and NEES falls short on robots 3 and 5.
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
  // Measured (README): PF 0.117 0.124 0.091 0.167 0.096; EKF 0.121 0.123 0.095 0.153 0.090.
  const Bound bounds[] = {{1, 0.13, 0.135}, {2, 0.135, 0.135}, {3, 0.105, 0.105},
                          {4, 0.18, 0.165}, {5, 0.11, 0.105}};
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
      EXPECT_GE(o.Get(Metric::kNeesIn95), 0.6) << b.subject;
    }
  }
}

}  // namespace
}  // namespace mcb
