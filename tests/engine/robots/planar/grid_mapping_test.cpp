// grid-mapping on the bundled lab-mapping scenario (the recorded path, the aligned lab map, the
// simulated laser): the known cases of issue 16, determinism, and spec errors at their pointer.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "mcb/runner/monte_carlo.h"
#include "mcb/runner/result_json.h"
#include "support/determinism.h"
#include "support/plan_fixture.h"
#include "support/result_compare.h"

namespace mcb {
namespace {

// Fewer beams than the default keep the tests fast; the path and the map are the real ones.
nlohmann::json Scenario(const nlohmann::json& laser) {
  return {{"robot", "planar"},
          {"source", {{"type", "simulated"},
                      {"path", "enmt482/planar/data.csv"},
                      {"beacons", "enmt482/planar/beacon_map.csv"},
                      {"map", "enmt482/lab-map/map.yaml"},
                      {"laser", laser}}}};
}

std::string Spec(const nlohmann::json& scenario, const nlohmann::json& filter, int trials,
                 const nlohmann::json& sweep = nullptr) {
  nlohmann::json j = {{"version", 1}, {"name", "mapping"}, {"scenario", scenario},
                      {"filter", filter}, {"trials", trials}, {"seed", 16}};
  if (!sweep.is_null()) j["sweep"] = sweep;
  return j.dump();
}

class GridMapping : public testing::PlanFixture {
 protected:
  JobResult Run(const std::string& spec, int threads = 2) { return PlanAndRun(spec, threads); }
  InputError Error(const std::string& spec) { return PlanError(spec); }
};

// Noiseless beams, and beams nearly so (0.5 mm, 2 mm): before the mapper marked the cell half
// a cell behind a reading (inverse_sensor_model.h), exactly noise-free beams gave kappa 1.0 only
// because each ends on the side of the cell it hits, and 0.5 mm of noise gave 0.86 (half the
// end points in the free cell in front); now 0.972, 0.967 and 0.966 (measured 2026-12-18).
TEST_F(GridMapping, TruePosesAndNoiselessBeamsGiveKappaAbove095OverTheCoveredCells) {
  const nlohmann::json noiseless = {{"beams", 90}, {"sigma_hit_m", 0.0}, {"z_short", 0.0},
                                    {"z_max", 0.0}, {"z_rand", 0.0}};
  const nlohmann::json sweep = {{"method", "grid"},
                                {"parameters", {{"scenario.source.laser.sigma_hit_m", {{"values", {0.0, 0.0005, 0.002}}}}}}};
  const JobResult r = Run(Spec(Scenario(noiseless), {{"type", "grid-mapping"}, {"pose_source", "truth"}}, 1, sweep));
  ASSERT_EQ(r.points.size(), 3u);
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const TrialOutcome& o = r.points[i].outcomes.at(0);
    ASSERT_FALSE(o.error) << o.error_message;
    EXPECT_GT(o.Get(Metric::kMapKappa), 0.95) << "point " << i;
    EXPECT_GT(o.Get(Metric::kMapAccuracy), 0.97) << "point " << i;
    // The run covers a real part of the lab, not a handful of cells.
    EXPECT_GT(o.Get(Metric::kMapCoverage), 0.2);
    EXPECT_LT(o.Get(Metric::kMapNnError), 0.05);  // one cell
    EXPECT_NEAR(o.Get(Metric::kAteRmse), 0.0, 1e-12);  // the pose source is the truth
    EXPECT_EQ(o.Get(Metric::kPositionRmse), 0.0);
  }
  // No cliff between exactly noise-free beams and nearly noise-free ones.
  EXPECT_NEAR(r.points[1].outcomes.at(0).Get(Metric::kMapKappa), r.points[0].outcomes.at(0).Get(Metric::kMapKappa), 0.02);
}

// map_alignment: a rigid offset of the whole trajectory is not an error of the map. Noise-free,
// unbiased odometry with a jump at step 1 (0.3 m, 0.1 rad) is the truth's path rigidly moved:
// mapped from it, the map scored after ate_rmse's alignment is the truth's (but for scan 0,
// taken before the jump), and scored in its own frame ("none") it is far off.
TEST_F(GridMapping, ARigidlyMovedTrajectoryMapsAsTheTruthAfterTheAlignment) {
  nlohmann::json scenario = Scenario({{"beams", 90}});
  scenario["source"]["odometry_noise_scale"] = 0.0;
  scenario["source"]["odometry_bias"] = false;
  scenario["events"] = {{{"type", "odometry_jump"}, {"step", 1}, {"dx_m", 0.3}, {"dheading_rad", 0.1}}};
  const nlohmann::json odometry = {{"type", "grid-mapping"}, {"pose_source", "odometry"}};
  const nlohmann::json sweep = {
      {"method", "list"},
      {"points", {nlohmann::json::object(), {{"filter.map_alignment", "none"}},
                  {{"filter", {{"type", "grid-mapping"}, {"pose_source", "truth"}}}}}}};
  const JobResult r = Run(Spec(scenario, odometry, 1, sweep));
  ASSERT_EQ(r.points.size(), 3u);
  for (const auto& p : r.points) ASSERT_FALSE(p.outcomes.at(0).error) << p.outcomes.at(0).error_message;
  const double aligned = r.points[0].outcomes.at(0).Get(Metric::kMapKappa);
  const double none = r.points[1].outcomes.at(0).Get(Metric::kMapKappa);
  const double truth = r.points[2].outcomes.at(0).Get(Metric::kMapKappa);
  std::printf("kappa: aligned %.4f, in its own frame %.4f, truth %.4f\n", aligned, none, truth);
  EXPECT_NEAR(aligned, truth, 0.01);
  EXPECT_LT(none, truth - 0.3);
  EXPECT_LT(r.points[0].outcomes.at(0).Get(Metric::kAteRmse), 0.01);  // rigid but for scan 0
}

TEST_F(GridMapping, OdometryAloneGivesAClearlyWorseMapPairedOverTrials) {
  // The same worlds (common random numbers) mapped from the truth and from the odometry: every
  // trial's kappa must drop, and the mean drop must exceed 4 standard errors of the paired
  // differences (a one-sided test at far below 1%).
  const nlohmann::json sweep = {{"method", "grid"},
                                {"parameters", {{"filter.pose_source", {{"values", {"truth", "odometry"}}}}}}};
  const int n = 4;
  const JobResult r = Run(Spec(Scenario({{"beams", 90}}), {{"type", "grid-mapping"}}, n, sweep));
  ASSERT_EQ(r.points.size(), 2u);
  double sum = 0, sq = 0;
  for (int k = 0; k < n; ++k) {
    const double truth = r.points[0].outcomes.at(k).Get(Metric::kMapKappa);
    const double odom = r.points[1].outcomes.at(k).Get(Metric::kMapKappa);
    EXPECT_LT(odom, truth) << "trial " << k;
    EXPECT_GT(r.points[1].outcomes.at(k).Get(Metric::kAteRmse), 0.05) << "trial " << k;
    sum += truth - odom;
    sq += (truth - odom) * (truth - odom);
  }
  const double mean = sum / n, sd = std::sqrt((sq - n * mean * mean) / (n - 1));
  EXPECT_GT(mean, 4.0 * sd / std::sqrt(n)) << "mean drop " << mean << ", sd " << sd;
  EXPECT_GT(mean, 0.05);
}

TEST_F(GridMapping, ResultsAreIdenticalOnOneAndTwoThreadsAndAcrossShards) {
  const std::string spec = Spec(Scenario({{"beams", 45}}), {{"type", "grid-mapping"}, {"pose_source", "odometry"}}, 3);
  auto plan = TryPlan(spec);
  ASSERT_TRUE(plan.ok()) << Describe(plan.error());
  const std::string one = testing::ExpectIdenticalOnThreadsAndShards(*plan);
  EXPECT_NE(one.find("\"map_kappa\""), std::string::npos);
}

// The report's speed claim (Part C: map quality falls as the robot drives faster) as a paired
// statement: the same worlds at 1x and 2x speed (scenario.source.speed), map_kappa's mean paired
// difference with its 95% t interval (n = 4, t = 3.182). In this simulation the claim does NOT
// hold: the path and the odometry increments are the same at 2x and the scan rate is fixed, so
// the only change is half as many scans per metre; coverage falls a little (the rarely seen,
// grazing cells drop out) and kappa over the covered cells rises (measured 2026-12-18 with the
// mapper marking the cell half a cell behind a reading: kappa +0.034 [0.026, 0.042], coverage
// -0.0078 [-0.0096, -0.0060]; with the default 360 beams and 8 trials kappa +0.039 [0.036,
// 0.041] and coverage no longer lower, +0.0005 [-0.0002, +0.0012]; +0.047 mapping from a
// 300-particle filter's estimate). What makes speed hurt a real map (scan
// skew while turning, slip growing with speed, scan matching) is not simulated; a test that
// fails here means the mapper or the laser changed what speed does.
TEST_F(GridMapping, TwiceTheSpeedLowersCoverageAndRaisesKappaPairedOverTrials) {
  const nlohmann::json sweep = {{"method", "grid"},
                                {"parameters", {{"scenario.source.speed", {{"values", {1, 2}}}}}}};
  const int n = 4;
  const JobResult r = Run(Spec(Scenario({{"beams", 90}}), {{"type", "grid-mapping"}, {"pose_source", "truth"}}, n, sweep));
  ASSERT_EQ(r.points.size(), 2u);
  auto paired = [&](Metric m) {
    double sum = 0, sq = 0;
    for (int k = 0; k < n; ++k) {
      EXPECT_EQ(r.points[0].outcomes.at(k).steps, r.points[1].outcomes.at(k).steps);
      const double d = r.points[1].outcomes.at(k).Get(m) - r.points[0].outcomes.at(k).Get(m);
      sum += d;
      sq += d * d;
    }
    const double mean = sum / n, half = 3.182 * std::sqrt((sq - n * mean * mean) / (n - 1) / n);
    return std::pair<double, double>{mean - half, mean + half};
  };
  const auto kappa = paired(Metric::kMapKappa), coverage = paired(Metric::kMapCoverage);
  EXPECT_GT(kappa.first, 0.0) << "map_kappa 2x - 1x: [" << kappa.first << ", " << kappa.second << "]";
  EXPECT_LT(coverage.second, 0.0) << "map_coverage 2x - 1x: [" << coverage.first << ", " << coverage.second << "]";
}

TEST_F(GridMapping, TheBundledScenarioRunsWithItsRecommendedFilter) {
  const JobResult r = Run(R"({"version": 1, "name": "m", "scenario": "lab-mapping", "trials": 1, "seed": 1,
                              "filter": {"type": "grid-mapping", "pose_source": "odometry"}})");
  ASSERT_EQ(r.points.size(), 1u);
  const TrialOutcome& o = r.points[0].outcomes.at(0);
  ASSERT_FALSE(o.error) << o.error_message;
  EXPECT_GT(o.Get(Metric::kMapKappa), 0.0);
  EXPECT_GT(o.Get(Metric::kRpeRmse), 0.0);
  // The CLI's summary table shows the map's figures beside the localisation ones.
  const std::string table = SummaryTable(r);
  char kappa[32];
  std::snprintf(kappa, sizeof kappa, "%.4g", o.Get(Metric::kMapKappa));
  const std::size_t row = table.find('\n');
  ASSERT_NE(row, std::string::npos) << table;
  for (const char* header : {"map_kappa", "map_iou", "map_coverage", "ate_rmse (m)"})
    EXPECT_NE(table.substr(0, row).find(header), std::string::npos) << header << " in\n" << table;
  EXPECT_NE(table.find(kappa, row), std::string::npos) << kappa << " in\n" << table;
}

TEST_F(GridMapping, BadLaserFieldsAreRejectedAtTheirPointer) {
  const nlohmann::json f = {{"type", "grid-mapping"}};
  EXPECT_EQ(Error(Spec(Scenario({{"beams", 0}}), f, 1)).where, "/scenario/source/laser/beams");
  EXPECT_EQ(Error(Spec(Scenario({{"max_range_m", -1.0}}), f, 1)).where, "/scenario/source/laser/max_range_m");
  EXPECT_EQ(Error(Spec(Scenario({{"fov_rad", 7.0}}), f, 1)).where, "/scenario/source/laser/fov_rad");
  EXPECT_EQ(Error(Spec(Scenario({{"rate_hz", "fast"}}), f, 1)).where, "/scenario/source/laser/rate_hz");
  const InputError typo = Error(Spec(Scenario({{"bemas", 10}}), f, 1));
  EXPECT_EQ(typo.where, "/scenario/source/laser/bemas");
  EXPECT_NE(typo.message.find("beams"), std::string::npos) << typo.message;
  const InputError zero = Error(Spec(Scenario({{"z_hit", 0}, {"z_short", 0}, {"z_max", 0}, {"z_rand", 0}}), f, 1));
  EXPECT_EQ(zero.where, "/scenario/source/laser/z_hit");
  EXPECT_NE(zero.message.find("z_rand"), std::string::npos) << zero.message;
  EXPECT_EQ(Error(Spec(Scenario(42), f, 1)).where, "/scenario/source/laser");
  nlohmann::json no_map = Scenario(nlohmann::json::object());
  no_map["source"].erase("map");
  const InputError map = Error(Spec(no_map, f, 1));
  EXPECT_EQ(map.where, "/scenario/source/laser");
  EXPECT_NE(map.message.find("map"), std::string::npos) << map.message;
  nlohmann::json slow = Scenario(nlohmann::json::object());
  slow["source"]["speed"] = 0.0;
  EXPECT_EQ(Error(Spec(slow, f, 1)).where, "/scenario/source/speed");
}

TEST_F(GridMapping, NeedsALaserAndAKnownPoseSource) {
  const InputError no_laser = Error(Spec("lab-sim", {{"type", "grid-mapping"}}, 1));
  EXPECT_EQ(no_laser.where, "/scenario/source");
  EXPECT_NE(no_laser.message.find("laser"), std::string::npos) << no_laser.message;
  const InputError pose = Error(Spec("lab-mapping", {{"type", "grid-mapping"}, {"pose_source", "gps"}}, 1));
  EXPECT_EQ(pose.where, "/filter/pose_source");
  const InputError thresh = Error(Spec("lab-mapping", {{"type", "grid-mapping"}, {"free_thresh", 0.7}}, 1));
  EXPECT_EQ(thresh.where, "/filter/free_thresh");
}

TEST_F(GridMapping, AnEstimatorsPosesMapTheSameTrialItLocalisesIn) {
  // pose_source "estimate": the particle filter runs first on the same trial, so the mapping
  // trial's position metrics are exactly the filter's own; and a localising filter maps better
  // than the odometry it corrects (paired, same worlds).
  const nlohmann::json pf = {{"type", "particle"}, {"particles", 300}};
  const nlohmann::json scenario = Scenario({{"beams", 45}});
  const JobResult alone = Run(Spec(scenario, pf, 2));
  const JobResult mapped = Run(Spec(scenario, {{"type", "grid-mapping"}, {"pose_source", "estimate"}, {"estimator", pf}}, 2));
  const JobResult odom = Run(Spec(scenario, {{"type", "grid-mapping"}, {"pose_source", "odometry"}}, 2));
  ASSERT_EQ(alone.points.size(), 1u);
  ASSERT_EQ(mapped.points.size(), 1u);
  ASSERT_EQ(odom.points.size(), 1u);
  for (int k = 0; k < 2; ++k) {
    const TrialOutcome& a = alone.points[0].outcomes.at(k);
    const TrialOutcome& m = mapped.points[0].outcomes.at(k);
    ASSERT_FALSE(m.error) << m.error_message;
    EXPECT_EQ(a.Get(Metric::kPositionRmse), m.Get(Metric::kPositionRmse)) << "trial " << k;
    EXPECT_EQ(a.Get(Metric::kNeesMean), m.Get(Metric::kNeesMean)) << "trial " << k;
    EXPECT_GT(m.Get(Metric::kMapKappa), odom.points[0].outcomes.at(k).Get(Metric::kMapKappa)) << "trial " << k;
    EXPECT_LT(m.Get(Metric::kAteRmse), odom.points[0].outcomes.at(k).Get(Metric::kAteRmse)) << "trial " << k;
  }
}

TEST_F(GridMapping, TheEstimatorIsCheckedAtItsOwnPointer) {
  const nlohmann::json s = Scenario(nlohmann::json::object());
  const InputError bad = Error(Spec(s, {{"type", "grid-mapping"}, {"pose_source", "estimate"},
                                        {"estimator", {{"type", "particle"}, {"particles", 0}}}}, 1));
  EXPECT_EQ(bad.where, "/filter/estimator/particles");
  EXPECT_EQ(Error(Spec(s, {{"type", "grid-mapping"}, {"pose_source", "estimate"}}, 1)).where, "/filter/pose_source");
  EXPECT_EQ(Error(Spec(s, {{"type", "grid-mapping"}, {"estimator", {{"type", "ekf"}}}}, 1)).where, "/filter/estimator");
  EXPECT_EQ(Error(Spec(s, {{"type", "grid-mapping"}, {"pose_source", "estimate"},
                           {"estimator", {{"type", "grid-mapping"}}}}, 1)).where, "/filter/estimator");
}

}  // namespace
}  // namespace mcb
