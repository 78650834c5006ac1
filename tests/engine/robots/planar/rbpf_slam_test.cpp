// rbpf-slam (Grisetti et al. 2007): copy-on-write tiled maps, the scan matcher on a synthetic
// room, and on the bundled lab-mapping world (the recorded path, the aligned lab map, the
// simulated laser) the noiseless known case, determinism, and spec errors at their pointer.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <memory>
#include <string>
#include <vector>

#include "mcb/core/angle.h"
#include "mcb/robots/planar/laser_simulator.h"
#include "mcb/robots/planar/log_odds_map.h"
#include "mcb/robots/planar/occupancy_grid.h"
#include "mcb/robots/planar/scan_matcher.h"
#include "mcb/robots/planar/tiled_log_odds_map.h"
#include "mcb/runner/monte_carlo.h"
#include "support/determinism.h"
#include "support/plan_fixture.h"

namespace mcb {
namespace {

// 90 beams keep the tests fast; the path and the map are the real ones.
nlohmann::json SlamScenario(nlohmann::json laser, nlohmann::json extra = nlohmann::json::object()) {
  nlohmann::json source = {{"type", "simulated"},
                           {"path", "enmt482/planar/data.csv"},
                           {"beacons", "enmt482/planar/beacon_map.csv"},
                           {"map", "enmt482/lab-map/map.yaml"},
                           {"laser", std::move(laser)}};
  source.update(extra);
  return {{"robot", "planar"}, {"source", source}};
}

std::string SlamSpec(const nlohmann::json& scenario, const nlohmann::json& filter, int trials,
                     const nlohmann::json& sweep = nullptr) {
  nlohmann::json j = {{"version", 1}, {"name", "slam"}, {"scenario", scenario},
                      {"filter", filter}, {"trials", trials}, {"seed", 16}};
  if (!sweep.is_null()) j["sweep"] = sweep;
  return j.dump();
}

class RbpfSlamJob : public testing::PlanFixture {
 protected:
  JobResult Run(const std::string& spec, int threads = 2) { return PlanAndRun(spec, threads); }
  InputError Error(const std::string& spec) { return PlanError(spec); }
};

TEST(TiledLogOddsMap, CopiesShareTilesUntilWrittenAndMatchTheFlatMap) {
  const OccupancyGrid frame(100, 70, 0.05, -1.0, -2.0,
                            std::vector<OccupancyGrid::Cell>(100 * 70, OccupancyGrid::Cell::kFree));
  TiledLogOddsMap a(frame.geometry(), LogOddsMapParams{});
  LogOddsMap flat(frame, LogOddsMapParams{});
  const std::vector<double> ranges = {0.5, 1.0, 1.23, 3.5}, angles = {0.0, 1.0, -2.0, 3.0};
  a.Integrate({0.3, 0.2, 0.1}, ranges, angles, 3.5);
  flat.Integrate({0.3, 0.2, 0.1}, ranges, angles, 3.5);
  EXPECT_EQ(a.Probabilities(), flat.Probabilities());  // one inverse sensor model
  EXPECT_GT(a.stored_tiles(), 0u);
  EXPECT_LT(a.stored_tiles(), 12u);  // of 4 x 3 tiles: only the observed ones are stored
  TiledLogOddsMap b = a;
  EXPECT_TRUE(b.SharesAllTilesWith(a));
  EXPECT_EQ(a.unique_tiles(), 0u);
  b.Integrate({0.3, 0.2, 0.1}, std::vector<double>{0.2}, std::vector<double>{0.0}, 3.5);
  EXPECT_FALSE(b.SharesAllTilesWith(a));
  EXPECT_EQ(b.unique_tiles(), 1u);  // the one tile that beam touched was copied
  EXPECT_EQ(a.Probabilities(), flat.Probabilities());  // the original is unchanged
}

// A room with a pillar, in a placed grid: scans from five poses build a map; the scan matcher's
// hill climb from a pose displaced by (4, -3) cm and 0.02 rad returns to within 1.5 cm and
// 0.01 rad of the truth, and the truth scores above poses 5 cm away.
TEST(ScanMatcher, HillClimbReturnsToTheTruePoseOnAMapOfEarlierScans) {
  const int w = 120, h = 80;
  std::vector<OccupancyGrid::Cell> cells(w * h, OccupancyGrid::Cell::kFree);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      if (r == 0 || c == 0 || r == h - 1 || c == w - 1 || (c > 70 && c < 75 && r > 30 && r < 36))
        cells[static_cast<std::size_t>(r * w + c)] = OccupancyGrid::Cell::kOccupied;
  const auto grid = std::make_shared<const OccupancyGrid>(OccupancyGrid(w, h, 0.05, 0, 0, cells).Placed({0.3, -0.2, 0.4}));
  LaserParams lp;
  lp.beams = 90;
  lp.sigma_hit_m = 0.0;
  lp.z_short = lp.z_max = lp.z_rand = 0.0;
  const LaserSimulator laser(grid, lp);
  TiledLogOddsMap map(grid->geometry(), LogOddsMapParams{});
  std::vector<double> ranges(90);
  auto at = [&](double gx, double gy, double gh) { return Compose(grid->grid_in_map(), Pose2{gx, gy, gh}); };
  for (int s = 0; s < 5; ++s) {
    const Pose2 t = at(1.0 + 0.4 * s, 1.5 + 0.1 * s, 0.2 * s);
    laser.Scan(t, 1, 0, static_cast<std::uint32_t>(s), ranges);
    map.Integrate(t, ranges, laser.beam_angles_rad(), lp.max_range_m);
  }
  const ScanMatcher matcher(ScanMatchParams{}, laser.beam_angles_rad(), lp.max_range_m);
  const Pose2 truth = at(3.1, 2.0, 0.9);
  laser.Scan(truth, 1, 0, 9, ranges);
  const double at_truth = matcher.Score(map, truth, ranges).log_likelihood;
  for (const Pose2& d : {Pose2{0.05, 0, 0}, Pose2{-0.05, 0, 0}, Pose2{0, 0.05, 0}, Pose2{0, -0.05, 0}})
    EXPECT_GT(at_truth, matcher.Score(map, {truth.x_m + d.x_m, truth.y_m + d.y_m, truth.heading_rad}, ranges).log_likelihood);
  ScanScore best;
  const Pose2 found = matcher.HillClimb(map, {truth.x_m + 0.04, truth.y_m - 0.03, truth.heading_rad + 0.02}, ranges,
                                        [](const Pose2&) { return 0.0; }, &best);
  EXPECT_LT(std::hypot(found.x_m - truth.x_m, found.y_m - truth.y_m), 0.015);
  EXPECT_LT(std::abs(AngleDiff(found.heading_rad, truth.heading_rad)), 0.01);
  EXPECT_GT(best.matched, best.used / 2);
}

// Noiseless odometry and beams, and a filter told so (motion noise 0: the 1 mm floor): the scan
// matches must not pull the trajectory away from the odometry's (measured 2026-12-18: ate_rmse
// 0.014 m, relation_error_m 0.011 m; the odometry's own position error is 0.019 m here, from
// the simulated truth's creep, not noise).
TEST_F(RbpfSlamJob, NoiselessOdometryAndBeamsKeepTheTrajectoryWithinCentimetres) {
  const nlohmann::json noiseless = {{"beams", 90}, {"sigma_hit_m", 0.0}, {"z_short", 0.0},
                                    {"z_max", 0.0}, {"z_rand", 0.0}};
  const nlohmann::json scenario =
      SlamScenario(noiseless, {{"odometry_noise_scale", 0.0}, {"odometry_bias", false}});
  const JobResult r = Run(SlamSpec(scenario, {{"type", "rbpf-slam"}, {"particles", 10}, {"srr", 0}, {"srt", 0},
                                              {"str", 0}, {"stt", 0}}, 1));
  ASSERT_EQ(r.points.size(), 1u);
  const TrialOutcome& slam = r.points[0].outcomes.at(0);
  ASSERT_FALSE(slam.error) << slam.error_message;
  EXPECT_LT(slam.Get(Metric::kAteRmse), 0.03);
  EXPECT_LT(slam.Get(Metric::kRelationError), 0.02);
  EXPECT_GT(slam.Get(Metric::kMapCoverage), 0.5);
  EXPECT_GT(slam.Get(Metric::kMapKappa), 0.3);
  EXPECT_GT(slam.Get(Metric::kResamples), 0.0);
}

TEST_F(RbpfSlamJob, ResultsAreIdenticalOnOneAndTwoThreadsAndAcrossShards) {
  const std::string spec = SlamSpec(SlamScenario({{"beams", 45}}), {{"type", "rbpf-slam"}, {"particles", 4}}, 3);
  auto plan = TryPlan(spec);
  ASSERT_TRUE(plan.ok()) << Describe(plan.error());
  const std::string one = testing::ExpectIdenticalOnThreadsAndShards(*plan);
  EXPECT_NE(one.find("\"relation_error_m\""), std::string::npos);
}

TEST_F(RbpfSlamJob, SpecErrorsNameTheirPointer) {
  const nlohmann::json s = SlamScenario({{"beams", 45}});
  EXPECT_EQ(Error(SlamSpec(s, {{"type", "rbpf-slam"}, {"particles", 0}}, 1)).where, "/filter/particles");
  EXPECT_EQ(Error(SlamSpec(s, {{"type", "rbpf-slam"}, {"resample_threshold", 1.5}}, 1)).where,
            "/filter/resample_threshold");
  EXPECT_EQ(Error(SlamSpec(s, {{"type", "rbpf-slam"}, {"match_beams", "many"}}, 1)).where, "/filter/match_beams");
  const InputError typo = Error(SlamSpec(s, {{"type", "rbpf-slam"}, {"particels", 10}}, 1));
  EXPECT_EQ(typo.where, "/filter/particels");
  EXPECT_NE(typo.message.find("particles"), std::string::npos) << typo.message;
  const InputError no_laser = Error(SlamSpec("lab-sim", {{"type", "rbpf-slam"}}, 1));
  EXPECT_EQ(no_laser.where, "/scenario/source");
  EXPECT_NE(no_laser.message.find("laser"), std::string::npos) << no_laser.message;
}

}  // namespace
}  // namespace mcb
