// The particle filter with the likelihood-field laser model on the bundled lab-laser scenario:
// laser alone (and with the beacons) localises far better than the odometry, paired over trials;
// results are identical across thread counts and shards; bad laser fields are errors at their
// pointer.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mcb/runner/monte_carlo.h"
#include "mcb/runner/result_json.h"
#include "support/determinism.h"
#include "support/plan_fixture.h"
#include "support/result_compare.h"

namespace mcb {
namespace {

std::string LaserSpec(const nlohmann::json& scenario, const nlohmann::json& filter, int trials,
                 const nlohmann::json& sweep = nullptr) {
  nlohmann::json j = {{"version", 1}, {"name", "laser"}, {"scenario", scenario},
                      {"filter", filter}, {"trials", trials}, {"seed", 16}};
  if (!sweep.is_null()) j["sweep"] = sweep;
  return j.dump();
}

// The laser filter of these tests: few particles keep them fast. Recovery off: augmented MCL
// has only uniform injection without sightings, which scatters a laser filter (README, Laser
// localisation).
nlohmann::json LaserFilter(const std::string& sensors = "laser") {
  return {{"type", "particle"}, {"particles", 200}, {"sensors", sensors}, {"recovery", "none"}};
}

class LaserLocalisation : public testing::PlanFixture {
 protected:
  JobResult Run(const std::string& spec, int threads = 2) { return PlanAndRun(spec, threads); }
  InputError Error(const std::string& spec) { return PlanError(spec); }
};

TEST_F(LaserLocalisation, LaserAloneAndWithBeaconsBeatTheOdometryByFarPairedOverTrials) {
  // Point 0: the odometry alone (grid-mapping's pose source, the same world per trial: common
  // random numbers); 1: the laser alone; 2: laser and beacons. Each trial's position RMSE of
  // the filters must be below a fifth of the odometry's; and the mean of log(RMSE ratio) must
  // be below log(1/5) by more than 4 standard errors of the paired differences.
  const nlohmann::json sweep = {
      {"method", "list"},
      {"points", {{{"filter", {{"type", "grid-mapping"}, {"pose_source", "odometry"}}}},
                  {{"filter", LaserFilter("laser")}},
                  {{"filter", LaserFilter("both")}}}}};
  const int n = 6;
  const JobResult r = Run(LaserSpec("lab-laser", LaserFilter(), n, sweep));
  ASSERT_EQ(r.points.size(), 3u);
  for (std::size_t p : {1u, 2u}) {
    double sum = 0, sq = 0;
    for (int k = 0; k < n; ++k) {
      const TrialOutcome& odom = r.points[0].outcomes.at(k);
      const TrialOutcome& pf = r.points[p].outcomes.at(k);
      ASSERT_FALSE(pf.error) << pf.error_message;
      const double ratio = pf.Get(Metric::kPositionRmse) / odom.Get(Metric::kPositionRmse);
      EXPECT_LT(ratio, 0.2) << "point " << p << ", trial " << k;
      EXPECT_LT(pf.Get(Metric::kPositionRmse), 0.15) << "point " << p << ", trial " << k;
      EXPECT_EQ(pf.Get(Metric::kLost), 0.0) << "point " << p << ", trial " << k;
      std::printf("point %zu trial %d: RMSE %.4f m, odometry %.4f m, ratio %.4f\n", p, k,
                  pf.Get(Metric::kPositionRmse), odom.Get(Metric::kPositionRmse), ratio);
      sum += std::log(ratio);
      sq += std::log(ratio) * std::log(ratio);
    }
    const double mean = sum / n, sd = std::sqrt(std::max(0.0, sq - n * mean * mean) / (n - 1));
    EXPECT_LT(mean + 4.0 * sd / std::sqrt(n), std::log(0.2)) << "point " << p << ": mean log ratio "
                                                            << mean << ", sd " << sd;
  }
}

TEST_F(LaserLocalisation, ResultsAreIdenticalOnOneAndTwoThreadsAndAcrossShards) {
  // lab-laser with a 90-beam laser (the simulated scans are most of a trial's cost).
  const nlohmann::json scenario = nlohmann::json::parse(R"({"robot": "planar", "source": {
      "type": "simulated", "path": "enmt482/planar/data.csv", "beacons": "enmt482/planar/beacon_map.csv",
      "map": "enmt482/lab-map/map.yaml", "laser": {"beams": 90}}})");
  nlohmann::json filter = LaserFilter("both");
  filter["particles"] = 60;
  filter["laser"] = {{"max_beams", 30}};
  const std::string spec = LaserSpec(scenario, filter, 3);
  auto plan = TryPlan(spec);
  ASSERT_TRUE(plan.ok()) << Describe(plan.error());
  testing::ExpectIdenticalOnThreadsAndShards(*plan);
}

TEST_F(LaserLocalisation, BadLaserFieldsAreErrorsAtTheirPointer) {
  auto with = [](const nlohmann::json& patch) {
    nlohmann::json f = LaserFilter();
    f.merge_patch(patch);
    return f;
  };
  const InputError sensors = Error(LaserSpec("lab-laser", with({{"sensors", "lidar"}}), 1));
  EXPECT_EQ(sensors.where, "/filter/sensors") << Describe(sensors);
  EXPECT_NE(sensors.message.find("beacons"), std::string::npos) << sensors.message;
  const InputError sigma = Error(LaserSpec("lab-laser", with({{"laser", {{"sigma_hit_m", 0.0}}}}), 1));
  EXPECT_EQ(sigma.where, "/filter/laser/sigma_hit_m") << Describe(sigma);
  const InputError beams = Error(LaserSpec("lab-laser", with({{"laser", {{"max_beams", 0}}}}), 1));
  EXPECT_EQ(beams.where, "/filter/laser/max_beams") << Describe(beams);
  const InputError typo = Error(LaserSpec("lab-laser", with({{"laser", {{"z_hits", 0.5}}}}), 1));
  EXPECT_EQ(typo.where, "/filter/laser/z_hits") << Describe(typo);
  const InputError mixture = Error(LaserSpec("lab-laser", with({{"laser", {{"z_hit", 0.0}, {"z_rand", 0.0}}}}), 1));
  EXPECT_EQ(mixture.where, "/filter/laser/z_rand") << Describe(mixture);
  // A source without a laser: the error names the filter's sensors and says what is missing.
  const InputError no_laser = Error(LaserSpec("lab-sim", LaserFilter(), 1));
  EXPECT_EQ(no_laser.where, "/filter/sensors") << Describe(no_laser);
  EXPECT_NE(no_laser.message.find("\"laser\""), std::string::npos) << no_laser.message;
  // A sweep of a bad value is named at its sweep path.
  const nlohmann::json sweep = {{"method", "grid"},
                                {"parameters", {{"filter.laser.z_hit", {{"values", {0.5, -1.0}}}}}}};
  const InputError swept = Error(LaserSpec("lab-laser", LaserFilter(), 1, sweep));
  EXPECT_NE(swept.where.find("z_hit"), std::string::npos) << Describe(swept);
}

}  // namespace
}  // namespace mcb
