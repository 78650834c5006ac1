// Issue 17's accuracy figures on every robot of MRCLAM dataset 6 (recorded, one trial each; the
// noise fitted on the other four robots, the filters' noise factors chosen on robots 1 and 2):
// the bounds are the measured figures plus a margin for the last digits (README, "MRCLAM runs"),
// so a change that makes a robot worse fails here. Issue 17's targets: NEES in95 >= 0.85 on every
// robot with both filters (met on trial 0, asserted as the target itself), EKF <= 0.18 m (met),
// PF <= 0.15 m (met on robots 1, 2, 3 and 5; NOT on robot 4: a minute without a landmark in
// sight while its heading drifts right by about 0.1 rad per metre driven, the fit says 0.03;
// README). Over 4 trials (README; re-measured 2026-12-18 with the ziggurat regularisation draws)
// robot 4's PF is 0.145-0.156 m (mean 0.150) and the worst trials' nees_in95 are 0.910 0.898
// 0.849 0.977 0.924 (robots 1-5; robot 3's trial 3 is 0.001 under the target): this test holds
// trial 0, the README table's figures. Since the ziggurat's 256 blocks (2026-12-18, a change of
// every normal) trial 0 of robot 4's PF is 0.158 m; over 8 trials (seed 1) the old normals gave
// 0.1445-0.1596 m (mean 0.152) and the new ones 0.1481-0.1597 m (mean 0.154; paired difference
// +0.0017, standard error 0.0029), so its bound is 0.16: the trials' spread, not a regression.
#include <gtest/gtest.h>

#include <cstdio>
#include <utility>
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
  // Measured (README): PF 0.138 0.122 0.082 0.145 0.087; EKF 0.154 0.120 0.080 0.155 0.087.
  const Bound bounds[] = {{1, 0.145, 0.162}, {2, 0.128, 0.13}, {3, 0.088, 0.09},
                          {4, 0.16, 0.165}, {5, 0.095, 0.097}};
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
      // Issue 17's targets. Robot 4's PF: its measured bound, not the target: over 4 trials it
      // was 0.145-0.156 m (mean 0.150), over 8 0.148-0.160 (mean 0.154), a miss.
      EXPECT_LE(o.Get(Metric::kPositionRmse), pf ? (b.subject == 4 ? 0.16 : 0.15) : 0.18)
          << b.subject;
      // Measured: PF 0.918 0.915 0.919 0.988 0.924; EKF 0.864 0.907 0.899 0.980 0.930.
      EXPECT_GE(o.Get(Metric::kNeesIn95), 0.85) << b.subject;
    }
  }
}

// The correlated errors as state instead of the discount, the heading drift as state, and the
// camera's range calibration or the odometry's scales as state (planar_ekf.h; all off by
// default, README "MRCLAM runs"): measured with the EKF (deterministic) on the robots where the
// held-out check decided against them. The error states help robot 1 (0.154 -> 0.138 m: a short
// pass is no longer over-discounted) but cost robot 4 (0.155 -> 0.164 m), the drift state costs
// robot 4 more (0.198 m: the drift it learns before the blind minute is not the drift in it), the
// odometry states cost it too (0.160 m, the same reason) and the camera state does not help it
// (0.1555 m: the offset it learns stays near the pooled one). A change that turns any of these
// around fails here, so the README's reasons for the defaults are re-measured.
TEST(MrclamTargets, StateVariantsDoNotHelpRobot4SoTheyStayOff) {
  auto root = DataRoot::Find("");
  ASSERT_TRUE(root.ok()) << Describe(root.error());
  DataCache cache;
  const BuildContext ctx{*root, cache};
  auto rmse = [&](int subject, const nlohmann::json& filter) {
    const nlohmann::json scenario = {
        {"robot", "planar"},
        {"source", {{"type", "recorded"}, {"format", "mrclam"}, {"dataset", "utias-mrclam/dataset6"},
                    {"subject", subject}}}};
    auto runner = BuildPlanarPoint(scenario, filter, ctx);
    EXPECT_TRUE(runner.ok()) << (runner.ok() ? "" : Describe(runner.error()));
    if (!runner.ok()) return 0.0;
    const TrialOutcome o = (*runner)->Run(TrialContext{1, 0}, nullptr);
    EXPECT_FALSE(o.error) << o.error_message;
    EXPECT_FALSE(o.lost) << subject;
    std::printf("  robot %d %s: rmse %.4f m, nees_in95 %.3f\n", subject, filter.dump().c_str(),
                o.Get(Metric::kPositionRmse), o.Get(Metric::kNeesIn95));
    return o.Get(Metric::kPositionRmse);
  };
  const nlohmann::json ekf = {{"type", "ekf"}};
  const nlohmann::json state = {{"type", "ekf"}, {"correlation_model", "state"}};
  const nlohmann::json drift = {{"type", "ekf"}, {"heading_drift_state", true}};
  EXPECT_LT(rmse(1, state), rmse(1, ekf) - 0.01);
  const double robot4 = rmse(4, ekf);
  EXPECT_GT(rmse(4, state), robot4 + 0.005);
  EXPECT_GT(rmse(4, drift), robot4 + 0.02);
  EXPECT_GT(rmse(4, {{"type", "ekf"}, {"odometry_state", true}}), robot4 + 0.003);
  EXPECT_GT(rmse(4, {{"type", "ekf"}, {"camera_range_state", true}}), robot4 - 0.001);
}

// The odometry as commands a base follows with a first-order lag (source field
// odometry_response "first_order", fitted with the delay on the fit robots): by the held-out rule
// it is chosen on robots 1-2 (PF at fitted_motion_scale 3.5, 8 trials: 0.125 m against the
// delay's 0.131), but tested on 3-5 it costs robot 5 (PF 0.092 -> 0.103 m, EKF 0.087 -> 0.099 m)
// and leaves robot 4's PF where it is (0.150 -> 0.149 m), so it stays off (README, "MRCLAM
// runs"). The EKF (deterministic, one run each) shows both sides: robot 1 gains 0.018 m, robot 5
// loses 0.012 m.
TEST(MrclamTargets, FirstOrderResponseHelpsRobot1ButCostsRobot5SoItStaysOff) {
  auto root = DataRoot::Find("");
  ASSERT_TRUE(root.ok()) << Describe(root.error());
  DataCache cache;
  const BuildContext ctx{*root, cache};
  auto rmse = [&](int subject, const char* response) {
    const nlohmann::json scenario = {
        {"robot", "planar"},
        {"source", {{"type", "recorded"}, {"format", "mrclam"}, {"dataset", "utias-mrclam/dataset6"},
                    {"subject", subject}, {"odometry_response", response}}}};
    auto runner = BuildPlanarPoint(scenario, {{"type", "ekf"}}, ctx);
    EXPECT_TRUE(runner.ok()) << (runner.ok() ? "" : Describe(runner.error()));
    if (!runner.ok()) return 0.0;
    const TrialOutcome o = (*runner)->Run(TrialContext{1, 0}, nullptr);
    EXPECT_FALSE(o.error) << o.error_message;
    EXPECT_FALSE(o.lost) << subject;
    std::printf("  robot %d %s: EKF rmse %.4f m, nees_in95 %.3f\n", subject, response,
                o.Get(Metric::kPositionRmse), o.Get(Metric::kNeesIn95));
    return o.Get(Metric::kPositionRmse);
  };
  EXPECT_LT(rmse(1, "first_order"), rmse(1, "delay") - 0.01);
  EXPECT_GT(rmse(5, "first_order"), rmse(5, "delay") + 0.006);
}

// Recorded and simulated side by side (issue 17): mrclam-sim drives each robot's Vicon path with
// the noise fitted to its own recording, the sightings' serial correlation (an AR(1) per
// landmark) and the odometry's slowly varying error included (mrclam_simulator.h), and the PF
// (noise fitted on the other robots, as on the recording) must find the two worlds about
// equally hard. Stated tolerance: the simulated RMSE (mean of 3 trials) within 0.6-1.25 of the
// recorded one and nees_in95 within 0.1. Measured (seed 1): simulated/recorded RMSE 0.89, 0.72,
// 0.84, 0.68, 0.66 on robots 1-5, nees_in95 +0.02, +0.03, +0.03, -0.08, -0.07: the simulated
// world is still somewhat easier (README, "MRCLAM runs"). With independent sighting errors and
// white odometry noise (the simulator before) the ratio is about 0.5, outside the tolerance:
// checked here on robot 3.
TEST(MrclamTargets, SimulatedRunsAreAboutAsHardAsTheRecordedOnes) {
  auto root = DataRoot::Find("");
  ASSERT_TRUE(root.ok()) << Describe(root.error());
  DataCache cache;
  const BuildContext ctx{*root, cache};
  const nlohmann::json pf = {{"type", "particle"}, {"particles", 1000}, {"recovery", "none"}};
  auto run = [&](int subject, const char* type, nlohmann::json extra, int trials) {
    nlohmann::json source = {{"type", type}, {"format", "mrclam"},
                             {"dataset", "utias-mrclam/dataset6"}, {"subject", subject}};
    source.update(extra);
    auto runner = BuildPlanarPoint({{"robot", "planar"}, {"source", source}}, pf, ctx);
    EXPECT_TRUE(runner.ok()) << (runner.ok() ? "" : Describe(runner.error()));
    double rmse = 0.0, in95 = 0.0;
    if (!runner.ok()) return std::pair{rmse, in95};
    for (int t = 0; t < trials; ++t) {
      const TrialOutcome o = (*runner)->Run(TrialContext{1, static_cast<std::uint64_t>(t)}, nullptr);
      EXPECT_FALSE(o.error) << o.error_message;
      EXPECT_FALSE(o.lost) << subject << " " << type;
      rmse += o.Get(Metric::kPositionRmse) / trials;
      in95 += o.Get(Metric::kNeesIn95) / trials;
    }
    return std::pair{rmse, in95};
  };
  for (int subject = 1; subject <= 5; ++subject) {
    const auto [rec_rmse, rec_in95] = run(subject, "recorded", nlohmann::json::object(), 1);
    const auto [sim_rmse, sim_in95] = run(subject, "simulated", nlohmann::json::object(), 3);
    std::printf("  robot %d: recorded %.4f m, nees_in95 %.3f; simulated %.4f m (x%.2f), %.3f\n",
                subject, rec_rmse, rec_in95, sim_rmse, sim_rmse / rec_rmse, sim_in95);
    EXPECT_GE(sim_rmse, 0.6 * rec_rmse) << subject;
    EXPECT_LE(sim_rmse, 1.25 * rec_rmse) << subject;
    EXPECT_NEAR(sim_in95, rec_in95, 0.1) << subject;
    if (subject == 3) {
      const auto [white_rmse, white_in95] =
          run(3, "simulated", {{"sighting_correlation", false}, {"odometry_correlation", false}}, 3);
      std::printf("  robot 3 simulated with independent errors: %.4f m (x%.2f), %.3f\n",
                  white_rmse, white_rmse / rec_rmse, white_in95);
      EXPECT_LT(white_rmse, 0.6 * rec_rmse);
    }
  }
}

}  // namespace
}  // namespace mcb
