// rbpf-slam (Grisetti et al. 2007): copy-on-write tiled maps, the scan matcher on a synthetic
// room, and on the bundled lab-mapping world (the recorded path, the aligned lab map, the
// simulated laser) the noiseless known case, determinism, and spec errors at their pointer.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mcb/core/angle.h"
#include "mcb/robots/planar/laser_simulator.h"
#include "mcb/robots/planar/log_odds_map.h"
#include "mcb/robots/planar/occupancy_grid.h"
#include "mcb/robots/planar/rbpf_slam.h"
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
                     const nlohmann::json& sweep = nullptr, int seed = 16) {
  nlohmann::json j = {{"version", 1}, {"name", "slam"}, {"scenario", scenario},
                      {"filter", filter}, {"trials", trials}, {"seed", seed}};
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

// motion_noise "calibrated": the planar calibration's odometry model propagated over the steps
// fed since the last processed scan. Straight readings of r (no turn) with a translation bias b
// are true steps of d = r / (1 + b); their noise is the reading's (CorrectedOdometrySigmas:
// var(trans) = a3 r^2 / (1 + b)^2 = a3 d^2, var(rot1) = var(rot2) = a2 r^2, no rotation bias),
// so after n of them var(x) = n a3 d^2, var(heading) = 2 n a2 r^2 (first order), and the
// increment is n d along x.
TEST(RbpfSlamMotion, TheCalibratedModelPropagatesTheOdometrysNoiseOverTheFedSteps) {
  const OccupancyGrid frame(40, 40, 0.05, 0.0, 0.0, std::vector<OccupancyGrid::Cell>(1600, OccupancyGrid::Cell::kFree));
  RbpfSlamParams p;
  p.particles = 2;
  p.motion_noise = SlamMotionNoise::kCalibrated;
  p.calibrated.alpha2 = 1e-3;
  p.calibrated.alpha3 = 4e-2;
  p.calibrated.alpha1 = p.calibrated.alpha4 = 0.0;
  p.calibrated.rot_floor_rad = p.calibrated.trans_floor_m = 0.0;
  p.calibrated.translation_bias = 0.02;
  const std::vector<double> angles = {0.0}, ranges = {0.5};
  RbpfSlam slam(frame.geometry(), p, angles, 3.5, {0.2, 0.2, 0.0}, {0.2, 0.2, 0.0}, MakeStream(1, 0, Purpose::kFilter));
  ASSERT_TRUE(slam.AddScan(0, {0.2, 0.2, 0.0}, ranges));  // the first scan: the increment restarts
  const int n = 20;
  const double d = 0.01 * 1.02;  // read; the true step is 0.01
  for (int k = 1; k <= n; ++k) slam.Feed({0.2 + k * d, 0.2, 0.0});
  const Eigen::Matrix3d& c = slam.calibrated_covariance();
  EXPECT_NEAR(slam.calibrated_increment().x_m, n * 0.01, 1e-12);
  EXPECT_NEAR(slam.calibrated_increment().heading_rad, 0.0, 1e-15);
  EXPECT_NEAR(c(0, 0), n * 4e-2 * 0.01 * 0.01, 1e-12);
  EXPECT_NEAR(c(2, 2), 2 * n * 1e-3 * d * d, 1e-12);
  EXPECT_GT(c(1, 1), 0.0);  // the heading's noise moves the later steps sideways
  EXPECT_NEAR(c(0, 1), 0.0, 1e-15);
  slam.Feed({0.2 + n * d, 0.2, 0.0});  // a repeated pose adds nothing
  EXPECT_NEAR(slam.calibrated_covariance()(0, 0), n * 4e-2 * 0.01 * 0.01, 1e-12);
}

// The known case of a model that matches its world: noise-free odometry and 2 mm beams (no
// short, max-range or random readings), and a filter told so (matcher sigma 5 mm, motion noise a
// tenth of gmapping's), on the same worlds as grid-mapping from the truth and from the odometry
// (list points). Its map's kappa must come within 0.05 of the truth's and its trajectory within
// a few millimetres of the truth (below). The truth's map at 2 mm must be as good as with exactly
// noise-free beams: since the mapper marks the cell half a cell behind a reading
// (inverse_sensor_model.h), a beam's small error no longer moves its mark into the free cell in
// front of the surface (before: kappa 1.0 noise-free, 0.86 at 0.5 mm, flat to 15 mm).
TEST_F(RbpfSlamJob, PreciseOdometryAndBeamsGiveTheTruthsKappaAndTrajectory) {
  const nlohmann::json precise = {{"beams", 90}, {"sigma_hit_m", 0.002}, {"z_short", 0.0},
                                  {"z_max", 0.0}, {"z_rand", 0.0}};
  const nlohmann::json scenario =
      SlamScenario(precise, {{"odometry_noise_scale", 0.0}, {"odometry_bias", false}});
  const nlohmann::json slam = {{"type", "rbpf-slam"}, {"particles", 10}, {"match_sigma_m", 0.005},
                               {"srr", 0.01}, {"srt", 0.02}, {"str", 0.01}, {"stt", 0.02}};
  const nlohmann::json sweep = {
      {"method", "list"},
      {"points", {nlohmann::json::object(),
                  {{"filter", {{"type", "grid-mapping"}, {"pose_source", "truth"}}}},
                  {{"filter", {{"type", "grid-mapping"}, {"pose_source", "odometry"}}}},
                  {{"filter", {{"type", "grid-mapping"}, {"pose_source", "truth"}}},
                   {"scenario.source.laser.sigma_hit_m", 0.0}}}}};
  const JobResult r = Run(SlamSpec(scenario, slam, 1, sweep));
  ASSERT_EQ(r.points.size(), 4u);
  for (const auto& p : r.points) ASSERT_FALSE(p.outcomes.at(0).error) << p.outcomes.at(0).error_message;
  const TrialOutcome& s = r.points[0].outcomes.at(0);
  const TrialOutcome& truth = r.points[1].outcomes.at(0);
  const TrialOutcome& odometry = r.points[2].outcomes.at(0);
  const TrialOutcome& noise_free = r.points[3].outcomes.at(0);
  EXPECT_GT(s.Get(Metric::kMapKappa), truth.Get(Metric::kMapKappa) - 0.05)
      << "slam " << s.Get(Metric::kMapKappa) << ", truth " << truth.Get(Metric::kMapKappa);
  // Noise-free odometry is the truth (since the simulator draws each reading from the truth's
  // step as the filters decompose it, it no longer drops the sideways part of short steps: the
  // 0.007 m above was that), so the trajectory is held to a few millimetres instead (measured
  // 0.0025 m).
  EXPECT_LT(odometry.Get(Metric::kAteRmse), 1e-6) << "odometry " << odometry.Get(Metric::kAteRmse);
  EXPECT_LT(s.Get(Metric::kAteRmse), 0.005) << "slam " << s.Get(Metric::kAteRmse);
  EXPECT_LT(s.Get(Metric::kRelationError), 0.01);
  EXPECT_GT(s.Get(Metric::kMapCoverage), 0.5);
  std::printf("kappa: slam %.3f, truth %.3f, odometry %.3f, truth with noise-free beams %.3f\n",
              s.Get(Metric::kMapKappa), truth.Get(Metric::kMapKappa), odometry.Get(Metric::kMapKappa),
              noise_free.Get(Metric::kMapKappa));
  EXPECT_GT(noise_free.Get(Metric::kMapKappa), 0.95);
  EXPECT_GT(truth.Get(Metric::kMapKappa), 0.95);
  EXPECT_NEAR(truth.Get(Metric::kMapKappa), noise_free.Get(Metric::kMapKappa), 0.02);
}

// Noisy odometry and the default noisy laser (lab-mapping's, at 90 beams), rbpf-slam at its
// defaults against grid-mapping from the odometry on the same worlds (common random numbers), on
// seed 1 (the defaults were chosen on seed 16; README Mapping has seeds 2 and 3 too). No trial
// may diverge (ate_rmse < 0.5 m), and both the trajectory and the map must beat the odometry's:
// ate_rmse lower on every trial, and the mean paired differences of ate_rmse and of map_kappa
// (both maps scored after ate_rmse's rigid alignment, map_alignment "trajectory", the default)
// beyond the one-sided 95% t bound (2.353 standard errors at n = 4). Measured 2026-12-18 (the
// mapper marking the cell half a cell behind a reading): ate_rmse 0.260 0.157 0.290 0.134 m
// against 0.461 0.441 0.661 0.754 m; map_kappa 0.469 0.689 0.312 0.461 against 0.089 0.169
// 0.027 0.010 (+0.41, standard error 0.05). Scored in their own frames ("none") the gain is
// +0.19, standard error 0.08.
TEST_F(RbpfSlamJob, NoisyOdometryTracksAndMapsBetterThanTheOdometryPairedOverTrialsAndNoTrialDiverges) {
  const nlohmann::json sweep = {
      {"method", "list"},
      {"points", {nlohmann::json::object(), {{"filter", {{"type", "grid-mapping"}, {"pose_source", "odometry"}}}}}}};
  const int n = 4;
  const JobResult r = Run(SlamSpec(SlamScenario({{"beams", 90}}), {{"type", "rbpf-slam"}}, n, sweep, 1));
  ASSERT_EQ(r.points.size(), 2u);
  std::vector<double> ate, kappa;
  for (int k = 0; k < n; ++k) {
    const TrialOutcome& s = r.points[0].outcomes.at(k);
    const TrialOutcome& o = r.points[1].outcomes.at(k);
    ASSERT_FALSE(s.error) << s.error_message;
    const double d = s.Get(Metric::kAteRmse) - o.Get(Metric::kAteRmse);
    std::printf("trial %d: kappa %.3f against %.3f, ate_rmse %.3f against %.3f m\n", k, s.Get(Metric::kMapKappa),
                o.Get(Metric::kMapKappa), s.Get(Metric::kAteRmse), o.Get(Metric::kAteRmse));
    EXPECT_LT(s.Get(Metric::kAteRmse), 0.5) << "trial " << k << " diverged";
    EXPECT_LT(d, 0.0) << "trial " << k;
    ate.push_back(d);
    kappa.push_back(s.Get(Metric::kMapKappa) - o.Get(Metric::kMapKappa));
  }
  auto mean_and_se = [n](const std::vector<double>& d) {
    double sum = 0, sq = 0;
    for (double x : d) sum += x, sq += x * x;
    const double mean = sum / n;
    return std::pair{mean, std::sqrt((sq - n * mean * mean) / (n - 1) / n)};
  };
  const auto [ate_mean, ate_se] = mean_and_se(ate);
  EXPECT_LT(ate_mean, -2.353 * ate_se) << "ate_rmse gain " << ate_mean << ", standard error " << ate_se;
  const auto [kappa_mean, kappa_se] = mean_and_se(kappa);
  EXPECT_GT(kappa_mean, 2.353 * kappa_se) << "map_kappa gain " << kappa_mean << ", standard error " << kappa_se;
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
