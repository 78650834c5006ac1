// MRCLAM scenarios end to end on the real dataset 6 (utias-mrclam/dataset6 under the data root):
// spec validation, the noise fit, the built-in filters on a recorded robot, the simulator, and
// determinism across thread counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>
#include <nlohmann/json.hpp>

#include "mcb/core/angle.h"
#include "mcb/core/data_cache.h"
#include "mcb/core/data_root.h"
#include "mcb/robots/planar/mrclam_noise_fit.h"
#include "mcb/robots/planar/mrclam_reader.h"
#include "mcb/runner/monte_carlo.h"
#include "mcb/runner/result_json.h"
#include "mcb/runner/trial.h"
#include "mcb/stats/trial_metrics.h"
#include "robots/planar/planar_point.h"
#include "robots/planar/planar_source_builder.h"
#include "support/plan_fixture.h"

namespace mcb {
namespace {

using nlohmann::json;

json Mrclam(const char* type = "recorded", int subject = 3, json extra = json::object()) {
  json source = {{"type", type}, {"format", "mrclam"}, {"dataset", "utias-mrclam/dataset6"},
                 {"subject", subject}};
  source.update(extra);
  return {{"robot", "planar"}, {"source", source}};
}

class MrclamSource : public ::testing::Test {
 protected:
  void SetUp() override {
    auto r = DataRoot::Find("");
    ASSERT_TRUE(r.ok()) << Describe(r.error());
    root_ = std::make_unique<DataRoot>(*r);
  }
  Expected<std::shared_ptr<const PlanarSource>> Build(const json& scenario) {
    return BuildPlanarSource(scenario, BuildContext{*root_, cache_});
  }
  std::string ErrorWhere(const json& scenario) {
    auto s = Build(scenario);
    EXPECT_FALSE(s.ok());
    if (s.ok()) return "";
    std::printf("  %s\n", Describe(s.error()).c_str());
    return s.error().where;
  }
  TrialOutcome RunOne(const json& scenario, const json& filter, std::uint64_t trial = 0) {
    auto runner = BuildPlanarPoint(scenario, filter, BuildContext{*root_, cache_});
    EXPECT_TRUE(runner.ok()) << (runner.ok() ? "" : Describe(runner.error()));
    if (!runner.ok()) return {};
    return (*runner)->Run(TrialContext{2026, trial}, nullptr);
  }
  std::unique_ptr<DataRoot> root_;
  DataCache cache_;
};

TEST_F(MrclamSource, EveryBadFieldIsNamed) {
  EXPECT_EQ(ErrorWhere(Mrclam("recorded", 3, {{"subject", 6}})), "/scenario/source/subject");
  EXPECT_EQ(ErrorWhere(Mrclam("recorded", 3, {{"subject", "three"}})), "/scenario/source/subject");
  EXPECT_EQ(ErrorWhere(Mrclam("recorded", 3, {{"dataset", "utias-mrclam/dataset9"}})),
            "/scenario/source/dataset");
  EXPECT_EQ(ErrorWhere(Mrclam("recorded", 3, {{"dataset", "../etc"}})), "/scenario/source/dataset");
  EXPECT_EQ(ErrorWhere(Mrclam("recorded", 3, {{"fit_subjects", {1, 2.5}}})),
            "/scenario/source/fit_subjects/1");
  EXPECT_EQ(ErrorWhere(Mrclam("recorded", 3, {{"fit_subjects", json::array()}})),
            "/scenario/source/fit_subjects");
  EXPECT_EQ(ErrorWhere(Mrclam("recorded", 3, {{"correlation_subjects", {7}}})),
            "/scenario/source/correlation_subjects/0");
  EXPECT_EQ(ErrorWhere(Mrclam("recorded", 3, {{"sensor_fit_subjects", {0.5}}})),
            "/scenario/source/sensor_fit_subjects/0");
  EXPECT_EQ(ErrorWhere(Mrclam("recorded", 3, {{"truth_max_gap_s", -1}})),
            "/scenario/source/truth_max_gap_s");
  EXPECT_EQ(ErrorWhere(Mrclam("recorded", 3, {{"sensor_noise_scale", 2}})),
            "/scenario/source/sensor_noise_scale");  // simulated only
  EXPECT_EQ(ErrorWhere(Mrclam("recorded", 3, {{"start_s", 5000}})), "/scenario/source/start_s");
  EXPECT_EQ(ErrorWhere(Mrclam("recorded", 3, {{"run", "x.csv"}})), "/scenario/source/run");
  EXPECT_EQ(ErrorWhere(Mrclam("recorded", 3, {{"odometry_response", "second_order"}})),
            "/scenario/source/odometry_response");
  EXPECT_EQ(ErrorWhere(Mrclam("recorded", 3, {{"odometry_time_constant_s", 0.1}})),
            "/scenario/source/odometry_time_constant_s");  // needs "first_order"
  EXPECT_EQ(ErrorWhere(Mrclam("recorded", 3, {{"odometry_response", "first_order"},
                                               {"odometry_time_constant_s", -0.1}})),
            "/scenario/source/odometry_time_constant_s");
  json s = Mrclam();
  s["source"].erase("subject");
  EXPECT_EQ(ErrorWhere(s), "/scenario/source/subject");
  s = Mrclam();
  s["source"]["format"] = "mrclam2";
  EXPECT_EQ(ErrorWhere(s), "/scenario/source/format");
  s = Mrclam();
  s["events"] = json::array({{{"type", "odometry_jump"}, {"step", 10}}});
  EXPECT_EQ(ErrorWhere(s), "/scenario/events");
}

TEST_F(MrclamSource, RecordedRunCarriesVelocitiesRangeBearingAndTheFitOfTheOtherRobots) {
  auto src = Build(Mrclam());
  ASSERT_TRUE(src.ok()) << Describe(src.error());
  const auto run = (*src)->Generate(1, 0);
  EXPECT_EQ(run.get(), (*src)->Generate(1, 7).get());
  EXPECT_GT(run->steps.size(), 55000u);
  EXPECT_EQ(run->odometry_kind, OdometryKind::kVelocity);
  EXPECT_EQ(run->sighting_kind, SightingKind::kRangeBearing);
  EXPECT_EQ((*src)->beacons().beacons.size(), 15u);
  EXPECT_GT(run->sightings.size(), 4000u);  // robot 3: 4348 landmark sightings
  const MrclamNoiseFit* fit = (*src)->fitted_noise();
  ASSERT_NE(fit, nullptr);
  EXPECT_EQ(fit->subjects, (std::vector<int>{1, 2, 4, 5}));
  std::printf("  fit on 1,2,4,5: range sigma %.4f/m bias %.4f m outliers %.3f, bearing sigma %.4f "
              "bias %.4f, v scale %.3f forward per rad %.4f q_v %.2e, w scale %.3f turn per m "
              "%.4f q_w %.2e, delays %.2f s %.2f s\n",
              fit->range_sigma_per_m, fit->range_bias_m, fit->range_outlier_fraction,
              fit->bearing_sigma_rad, fit->bearing_bias_rad, fit->odometry.v_scale,
              fit->odometry.forward_per_rad, fit->odometry.q_v_m2ps, fit->odometry.w_scale,
              fit->odometry.turn_per_m, fit->odometry.q_w_rad2ps, fit->odometry_delay_s,
              fit->sighting_delay_s);
  // The dataset's README: median |range error| 0.07-0.13 m at 3-4 m, bearing 0.004-0.014 rad;
  // the odometry reads the speed about right going straight but over-reads it in turns (the
  // centre loses about 0.1 m per radian turned), and the robots drift right by a few hundredths
  // of a radian per metre (measured on each robot alone: -0.02 to -0.06 on robots 1-4).
  EXPECT_GT(fit->range_sigma_per_m, 0.01);
  EXPECT_LT(fit->range_sigma_per_m, 0.06);
  EXPECT_GT(fit->bearing_sigma_rad, 0.003);
  EXPECT_LT(fit->bearing_sigma_rad, 0.02);
  EXPECT_GT(fit->odometry.v_scale, 0.98);
  EXPECT_LT(fit->odometry.v_scale, 1.08);
  EXPECT_GT(fit->odometry.forward_per_rad, -0.15);
  EXPECT_LT(fit->odometry.forward_per_rad, -0.05);
  EXPECT_GT(fit->odometry.turn_per_m, -0.08);
  EXPECT_LT(fit->odometry.turn_per_m, -0.01);
  EXPECT_GT(fit->odometry.w_scale, 0.9);
  EXPECT_LT(fit->odometry.w_scale, 1.0);
  // The heavy tail: beyond 3 sigma twice as often as a Gaussian's 0.27% at least.
  EXPECT_GT(fit->range_outlier_fraction, 0.0054);
  // The velocities lead the Vicon motion by about 0.2 s; the camera lags by less than 0.15 s.
  EXPECT_GT(fit->odometry_delay_s, 0.15);
  EXPECT_LT(fit->odometry_delay_s, 0.3);
  EXPECT_LE(fit->sighting_delay_s, 0.15);
  // A landmark's errors repeat between its sightings (sighting_correlation.h): measured on
  // dataset 6, range errors about 0.85 correlated at short lags, decaying over 8-11 s; bearing
  // errors about 0.4, over 11-20 s.
  std::printf("  serial correlation: range %.2f over %.1f s, bearing %.2f over %.1f s\n",
              fit->correlation.range_fraction, fit->correlation.range_time_s,
              fit->correlation.bearing_fraction, fit->correlation.bearing_time_s);
  EXPECT_GT(fit->correlation.range_fraction, 0.6);
  EXPECT_LE(fit->correlation.range_fraction, 1.0);
  EXPECT_GT(fit->correlation.range_time_s, 3.0);
  EXPECT_LT(fit->correlation.range_time_s, 30.0);
  EXPECT_GT(fit->correlation.bearing_fraction, 0.2);
  EXPECT_LT(fit->correlation.bearing_fraction, 0.7);
  EXPECT_GT(fit->correlation.bearing_time_s, 3.0);
  EXPECT_LT(fit->correlation.bearing_time_s, 60.0);
  // fit_subjects chooses the robots.
  auto self = Build(Mrclam("recorded", 3, {{"fit_subjects", {3}}}));
  ASSERT_TRUE(self.ok());
  EXPECT_EQ((*self)->fitted_noise()->subjects, std::vector<int>{3});
  EXPECT_NE((*self)->fitted_noise()->range_sigma_per_m, fit->range_sigma_per_m);
}

// correlation_subjects / sensor_fit_subjects take the sightings' serial correlation / the whole
// sighting model (biases, sigmas, tail, correlation, camera latency) from other robots than
// fit_subjects, e.g. the robot's own sightings against its own Vicon truth; the rest stays the
// held-out fit's. Robot 4's own sightings differ from the others' (range bias +0.063 m against
// +0.004 m, range correlation 0.97 against 0.85: README, "MRCLAM runs").
TEST_F(MrclamSource, FirstOrderResponseIsFittedOnTheFitRobotsAndOffByDefault) {
  // The odometry rows are commands: the base follows them with a delay and a lag (fitted on the
  // fit robots, 1, 2, 4, 5 for robot 3), whose mean delay (delay + time constant) is about the
  // delay alone. Off by default (README "MRCLAM runs": it does not pass the held-out test).
  auto plain = Build(Mrclam());
  ASSERT_TRUE(plain.ok()) << Describe(plain.error());
  auto lagged = Build(Mrclam("recorded", 3, {{"odometry_response", "first_order"}}));
  ASSERT_TRUE(lagged.ok()) << Describe(lagged.error());
  const MrclamNoiseFit& a = *(*plain)->fitted_noise();
  const MrclamNoiseFit& b = *(*lagged)->fitted_noise();
  std::printf("  delay alone %.2f s; first order: delay %.2f s, time constant %.2f s\n",
              a.odometry_delay_s, b.odometry_delay_s, b.odometry_time_constant_s);
  EXPECT_EQ(a.odometry_time_constant_s, 0.0);
  EXPECT_GT(b.odometry_time_constant_s, 0.08);
  EXPECT_LT(b.odometry_time_constant_s, 0.18);
  EXPECT_LT(b.odometry_delay_s, a.odometry_delay_s - 0.05);
  EXPECT_NEAR(b.odometry_delay_s + b.odometry_time_constant_s, a.odometry_delay_s, 0.05);
  // The run the filters get follows the fitted lag: a turn rate that varies less than the commands.
  const auto run_a = (*plain)->Generate(1, 0), run_b = (*lagged)->Generate(1, 0);
  ASSERT_EQ(run_a->steps.size(), run_b->steps.size());
  double jumps_a = 0.0, jumps_b = 0.0;
  for (std::size_t k = 1; k < run_a->steps.size(); ++k) {
    jumps_a += std::abs(run_a->steps[k].odom_w_radps - run_a->steps[k - 1].odom_w_radps);
    jumps_b += std::abs(run_b->steps[k].odom_w_radps - run_b->steps[k - 1].odom_w_radps);
  }
  EXPECT_LT(jumps_b, 0.75 * jumps_a);  // 0.60 on robot 3
  // A given time constant is used as it is.
  auto fixed = Build(Mrclam("recorded", 3, {{"odometry_response", "first_order"},
                                            {"odometry_time_constant_s", 0.05}}));
  ASSERT_TRUE(fixed.ok()) << Describe(fixed.error());
  EXPECT_EQ((*fixed)->fitted_noise()->odometry_time_constant_s, 0.05);
}

TEST_F(MrclamSource, TheInterpolatedViconTruthIsGoodToMillimetresAcrossItsGaps) {
  // The truth at a step inside a Vicon gap is the line between the samples around it
  // (mrclam_run.h). Judged by leaving samples out: over stretches sampled densely (45 intervals
  // under 0.04 s), interpolating across 0.33 s (the longest gap under truth_max_gap_s on dataset
  // 6) from the samples either side reproduces the left-out samples to a few millimetres and
  // hundredths of a radian. Measured on robots 1-5: position p99 3.1-4.3 mm, max 8.3 mm; heading
  // p99 0.024-0.031 rad, max 0.060 rad; in turns faster than 0.3 rad/s no worse (p99 2.7 mm,
  // 0.025 rad); 0.6-0.9% of steps lie in a gap of 0.05-0.5 s. So the metrics are not judged
  // against a bad truth there.
  const auto dir = root_->ResolveFile("utias-mrclam/dataset6/Barcodes.dat", "dataset")->parent_path();
  std::vector<double> position_err, heading_err;
  for (int n : {1, 2, 3, 4, 5}) {
    auto rec = ReadMrclamRecording(dir, "utias-mrclam/dataset6", n);
    ASSERT_TRUE(rec.ok()) << Describe(rec.error());
    const auto& gt = rec->truth;
    std::size_t i = 0;
    while (i + 60 < gt.size()) {
      bool dense = true;
      for (std::size_t k = i; k < i + 45 && dense; ++k) dense = gt[k + 1].time_s - gt[k].time_s < 0.04;
      if (!dense) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (gt[j].time_s < gt[i].time_s + 0.33) ++j;
      const std::vector<MrclamTruthRow> ends = {gt[i], gt[j]};
      for (std::size_t k = i + 1; k < j; ++k) {
        const auto p = InterpolateTruth(ends, gt[k].time_s, 0.5);
        ASSERT_TRUE(p.has_value());
        position_err.push_back(std::hypot(p->x_m - gt[k].x_m, p->y_m - gt[k].y_m));
        heading_err.push_back(std::abs(AngleDiff(p->heading_rad, gt[k].heading_rad)));
      }
      i += 60;
    }
  }
  ASSERT_GT(position_err.size(), 10000u);
  auto p99 = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(0.99 * static_cast<double>(v.size() - 1))];
  };
  const double pos99 = p99(position_err), head99 = p99(heading_err);
  const double pos_max = *std::max_element(position_err.begin(), position_err.end());
  std::printf("  0.33 s interpolation: position p99 %.2f mm max %.2f mm, heading p99 %.4f rad\n",
              1000 * pos99, 1000 * pos_max, head99);
  EXPECT_LT(pos99, 0.006);
  EXPECT_LT(pos_max, 0.015);
  EXPECT_LT(head99, 0.04);
}

TEST_F(MrclamSource, TheSightingModelCanComeFromOtherRobotsThanTheOdometry) {
  auto held_out = Build(Mrclam("recorded", 4));
  auto own = Build(Mrclam("recorded", 4, {{"fit_subjects", {4}}}));
  auto corr = Build(Mrclam("recorded", 4, {{"correlation_subjects", {4}}}));
  auto sens = Build(Mrclam("recorded", 4, {{"sensor_fit_subjects", {4}}}));
  ASSERT_TRUE(held_out.ok() && own.ok() && corr.ok() && sens.ok());
  const MrclamNoiseFit& h = *(*held_out)->fitted_noise();
  const MrclamNoiseFit& o = *(*own)->fitted_noise();
  const MrclamNoiseFit& c = *(*corr)->fitted_noise();
  const MrclamNoiseFit& s = *(*sens)->fitted_noise();
  EXPECT_GT(o.correlation.range_fraction, h.correlation.range_fraction + 0.05);
  EXPECT_GT(o.range_bias_m, h.range_bias_m + 0.03);
  EXPECT_EQ(c.correlation.range_fraction, o.correlation.range_fraction);
  EXPECT_EQ(c.correlation.bearing_time_s, o.correlation.bearing_time_s);
  EXPECT_EQ(c.range_bias_m, h.range_bias_m);
  EXPECT_EQ(s.correlation.bearing_fraction, o.correlation.bearing_fraction);
  EXPECT_EQ(s.range_bias_m, o.range_bias_m);
  EXPECT_EQ(s.bearing_sigma_rad, o.bearing_sigma_rad);
  EXPECT_EQ(s.range_outlier_fraction, o.range_outlier_fraction);
  EXPECT_EQ(s.sighting_delay_s, o.sighting_delay_s);
  for (const MrclamNoiseFit* f : {&c, &s}) {  // the odometry stays the held-out fit's
    EXPECT_EQ(f->subjects, h.subjects);
    EXPECT_EQ(f->odometry.w_scale, h.odometry.w_scale);
    EXPECT_EQ(f->odometry.q_w_rad2ps, h.odometry.q_w_rad2ps);
    EXPECT_EQ(f->odometry_delay_s, h.odometry_delay_s);
  }
}

TEST_F(MrclamSource, CalibrateMrclamIsTheFitTheFiltersGet) {
  // What `mcbench calibrate --dataset` prints is the fit an MRCLAM scenario hands its filters.
  auto src = Build(Mrclam("recorded", 4));
  ASSERT_TRUE(src.ok()) << Describe(src.error());
  const MrclamNoiseFit& used = *(*src)->fitted_noise();
  std::vector<MrclamRecording> recs;
  const auto dir = root_->ResolveFile("utias-mrclam/dataset6/Barcodes.dat", "dataset")->parent_path();
  for (int n : {1, 2, 3, 5}) {
    auto rec = ReadMrclamRecording(dir, "utias-mrclam/dataset6", n);
    ASSERT_TRUE(rec.ok()) << Describe(rec.error());
    recs.push_back(std::move(*rec));
  }
  MrclamRunOptions options;
  options.odometry_delay_s = options.sighting_delay_s = -1.0;  // fitted, as the scenario does
  const MrclamNoiseFit fit =
      CalibrateMrclam({&recs[0], &recs[1], &recs[2], &recs[3]}, {1, 2, 3, 5}, options);
  EXPECT_EQ(fit.subjects, used.subjects);
  EXPECT_EQ(fit.sightings, used.sightings);
  EXPECT_EQ(fit.windows, used.windows);
  EXPECT_EQ(fit.odometry_delay_s, used.odometry_delay_s);
  EXPECT_EQ(fit.sighting_delay_s, used.sighting_delay_s);
  EXPECT_EQ(fit.range_sigma_per_m, used.range_sigma_per_m);
  EXPECT_EQ(fit.bearing_bias_rad, used.bearing_bias_rad);
  EXPECT_EQ(fit.odometry.v_scale, used.odometry.v_scale);
  EXPECT_EQ(fit.odometry.forward_per_rad, used.odometry.forward_per_rad);
  EXPECT_EQ(fit.odometry.turn_per_m, used.odometry.turn_per_m);
  EXPECT_EQ(fit.odometry.q_w_rad2ps, used.odometry.q_w_rad2ps);
  const std::string text = fit.Describe();
  EXPECT_NE(text.find("fitted on robot(s) 1,2,3,5"), std::string::npos) << text;
  EXPECT_NE(text.find("m per rad turned"), std::string::npos) << text;
}

TEST_F(MrclamSource, ParticleFilterAndEkfTrackRobot3WithinTheTargets) {
  const TrialOutcome pf =
      RunOne(Mrclam(), {{"type", "particle"}, {"particles", 1000}, {"recovery", "none"}});
  ASSERT_FALSE(pf.error) << pf.error_message;
  std::printf("  PF: rmse %.4f m, nees_in95 %.3f, lost %d\n", pf.Get(Metric::kPositionRmse),
              pf.Get(Metric::kNeesIn95), pf.lost ? 1 : 0);
  EXPECT_LE(pf.Get(Metric::kPositionRmse), 0.15);
  EXPECT_FALSE(pf.lost);
  const TrialOutcome ekf = RunOne(Mrclam(), {{"type", "ekf"}});
  ASSERT_FALSE(ekf.error) << ekf.error_message;
  std::printf("  EKF: rmse %.4f m, nees_in95 %.3f, lost %d\n", ekf.Get(Metric::kPositionRmse),
              ekf.Get(Metric::kNeesIn95), ekf.lost ? 1 : 0);
  EXPECT_LE(ekf.Get(Metric::kPositionRmse), 0.18);
  EXPECT_FALSE(ekf.lost);
  // The orientation term needs full-pose sightings: a clear trial error, not a silent switch.
  const TrialOutcome orientation =
      RunOne(Mrclam(), {{"type", "particle"}, {"particles", 10}, {"use_orientation", true}});
  EXPECT_TRUE(orientation.error);
  EXPECT_NE(orientation.error_message.find("range and bearing"), std::string::npos);
}

// Robot 3 sees one landmark for long stretches: weighing its repeated sightings as independent
// makes the EKF overconfident (measured: nees_in95 0.64, 0.103 m), the fitted serial correlation
// makes it consistent and more accurate (0.90, 0.080 m; README, "MRCLAM runs").
TEST_F(MrclamSource, TheSightingsSerialCorrelationMakesTheEkfConsistentOnRobot3) {
  const TrialOutcome with = RunOne(Mrclam(), {{"type", "ekf"}});
  const TrialOutcome without = RunOne(Mrclam(), {{"type", "ekf"}, {"fitted_correlation", false}});
  ASSERT_FALSE(with.error) << with.error_message;
  ASSERT_FALSE(without.error) << without.error_message;
  std::printf("  EKF robot 3: correlated %.4f m, nees_in95 %.3f; independent %.4f m, %.3f\n",
              with.Get(Metric::kPositionRmse), with.Get(Metric::kNeesIn95),
              without.Get(Metric::kPositionRmse), without.Get(Metric::kNeesIn95));
  EXPECT_GE(with.Get(Metric::kNeesIn95), 0.85);
  EXPECT_LT(without.Get(Metric::kNeesIn95), 0.75);
  EXPECT_LT(with.Get(Metric::kPositionRmse), without.Get(Metric::kPositionRmse) - 0.01);
}

TEST_F(MrclamSource, SimulatorDrivesTheViconPathWithTheFittedNoise) {
  auto src = Build(Mrclam("simulated"));
  ASSERT_TRUE(src.ok()) << Describe(src.error());
  auto recorded = Build(Mrclam());
  ASSERT_TRUE(recorded.ok());
  const auto rec = (*recorded)->Generate(0, 0);
  const auto a = (*src)->Generate(4, 0), a2 = (*src)->Generate(4, 0), b = (*src)->Generate(4, 1);
  ASSERT_EQ(a->steps.size(), rec->steps.size());
  EXPECT_EQ(a->sightings.size(), rec->sightings.size());
  for (const auto& s : a->steps) ASSERT_TRUE(s.reference_valid);
  EXPECT_EQ(a->steps[1000].odom_v_mps, a2->steps[1000].odom_v_mps);  // pure in (seed, trial)
  EXPECT_NE(a->steps[1000].odom_v_mps, b->steps[1000].odom_v_mps);
  // Fitting simulated runs gives back the simulator's noise (its own robot's fit). Pooled over
  // six trials: the errors are serially correlated as on the recording (a landmark's range
  // error about 0.8 correlated over 10 s), so one run holds few independent samples of the
  // bias (measured: one trial's refit bias varies by 0.011 m sd over 12 trials of seeds 4 and
  // 9; pooled over six about 0.0045 m, so the 0.015 m below is about 3 sd).
  auto self = Build(Mrclam("recorded", 3, {{"fit_subjects", {3}}}));
  ASSERT_TRUE(self.ok());
  const MrclamNoiseFit& truth = *(*self)->fitted_noise();
  std::vector<std::shared_ptr<const PlanarRun>> pool = {a, b};
  for (std::uint64_t t = 2; t < 6; ++t) pool.push_back((*src)->Generate(4, t));
  std::vector<const PlanarRun*> pooled;
  for (const auto& p : pool) pooled.push_back(p.get());
  const MrclamNoiseFit refit =
      FitMrclamNoise(pooled, std::vector<int>(pooled.size(), 3), (*src)->beacons());
  // The serial correlations the simulator draws (fraction exp(-dt / time)) are measured back.
  std::printf("  refit correlation: range %.2f / %.1f s (drawn %.2f / %.1f s), bearing %.2f / "
              "%.1f s (%.2f / %.1f s), odometry turn %.2f / %.1f s (%.2f / %.1f s)\n",
              refit.correlation.range_fraction, refit.correlation.range_time_s,
              truth.correlation.range_fraction, truth.correlation.range_time_s,
              refit.correlation.bearing_fraction, refit.correlation.bearing_time_s,
              truth.correlation.bearing_fraction, truth.correlation.bearing_time_s,
              refit.odometry_correlation.turn_fraction, refit.odometry_correlation.turn_time_s,
              truth.odometry_correlation.turn_fraction, truth.odometry_correlation.turn_time_s);
  EXPECT_NEAR(refit.correlation.range_fraction, truth.correlation.range_fraction, 0.1);
  EXPECT_NEAR(refit.correlation.bearing_fraction, truth.correlation.bearing_fraction, 0.1);
  EXPECT_NEAR(refit.odometry_correlation.forward_fraction,
              truth.odometry_correlation.forward_fraction, 0.1);
  EXPECT_NEAR(refit.odometry_correlation.turn_fraction, truth.odometry_correlation.turn_fraction,
              0.06);
  // Independent draws (sighting_correlation false) are measured as uncorrelated.
  auto white = Build(Mrclam("simulated", 3, {{"sighting_correlation", false},
                                             {"odometry_correlation", false}}));
  ASSERT_TRUE(white.ok()) << Describe(white.error());
  const auto w = (*white)->Generate(4, 0);
  const MrclamNoiseFit white_fit = FitMrclamNoise({w.get()}, {3}, (*white)->beacons());
  EXPECT_LT(white_fit.correlation.range_fraction, 0.15);
  EXPECT_LT(white_fit.odometry_correlation.turn_fraction, 0.05);
  EXPECT_NEAR(refit.range_sigma_per_m, truth.range_sigma_per_m, 0.15 * truth.range_sigma_per_m);
  EXPECT_NEAR(refit.bearing_sigma_rad, truth.bearing_sigma_rad, 0.15 * truth.bearing_sigma_rad);
  EXPECT_NEAR(refit.range_bias_m, truth.range_bias_m, 0.015);
  // Per-step projections vs whole-window chords: curvature biases the refit scale by ~2%.
  EXPECT_NEAR(refit.odometry.v_scale, truth.odometry.v_scale, 0.03);
  EXPECT_NEAR(refit.odometry.q_v_m2ps, truth.odometry.q_v_m2ps, 0.25 * truth.odometry.q_v_m2ps);
  EXPECT_NEAR(refit.odometry.forward_per_rad, truth.odometry.forward_per_rad, 0.02);
  EXPECT_NEAR(refit.odometry.w_scale, truth.odometry.w_scale, 0.03);
  // The turn noise split into per second and per radian turned (odometry_turn_split): the
  // recording's turn residuals grow with the angle turned (measured on robot 3's own run:
  // about 1.5e-4 rad^2/s + 2e-3 rad^2 per rad, where the pooled q_w is 3e-4 rad^2/s), while the
  // simulator draws turn noise per second only, and its refit finds (almost) no per-radian part.
  std::printf("  turn noise split: recording %.3g rad2/s + %.3g rad2/rad (pooled %.3g); "
              "simulated %.3g + %.3g (pooled %.3g)\n",
              truth.odometry_turn_split.q_w_rad2ps, truth.odometry_turn_split.q_w_per_rad,
              truth.odometry.q_w_rad2ps, refit.odometry_turn_split.q_w_rad2ps,
              refit.odometry_turn_split.q_w_per_rad, refit.odometry.q_w_rad2ps);
  EXPECT_GT(truth.odometry_turn_split.q_w_per_rad, 1e-3);
  EXPECT_LT(truth.odometry_turn_split.q_w_rad2ps, 0.7 * truth.odometry.q_w_rad2ps);
  EXPECT_EQ(truth.odometry.q_w_per_rad, 0.0);
  EXPECT_LT(refit.odometry_turn_split.q_w_per_rad, 0.25 * truth.odometry_turn_split.q_w_per_rad);
  EXPECT_GT(refit.odometry_turn_split.q_w_rad2ps, 0.7 * refit.odometry.q_w_rad2ps);
  // The filters' fitted_turn_noise: both parts times the motion scale, the sigma of a step
  // sqrt(q_w dt + q_w_per_rad |w_scale w dt|).
  BeaconSensorParams sensor;
  MotionModelParams motion;
  ApplyMrclamNoiseFit(truth, 3.0, 2.0, true, /*turn_split=*/true, &sensor, &motion);
  const VelocityOdometryNoise& split = truth.odometry_turn_split;
  EXPECT_DOUBLE_EQ(motion.rate.TurnSigma(0.3, 0.5),
                   std::sqrt(2.0 * (split.q_w_rad2ps * 0.5 +
                                    split.q_w_per_rad * std::abs(split.w_scale * 0.3 * 0.5))));
  ApplyMrclamNoiseFit(truth, 3.0, 2.0, true, /*turn_split=*/false, &sensor, &motion);
  EXPECT_DOUBLE_EQ(motion.rate.TurnSigma(0.3, 0.5), std::sqrt(2.0 * truth.odometry.q_w_rad2ps * 0.5));
  // The simulator puts the turn noise into the measured turn rate, a regressor of the refit
  // (errors in variables), which biases the small drift term towards zero by about a third.
  EXPECT_NEAR(refit.odometry.turn_per_m, truth.odometry.turn_per_m, 0.025);
  EXPECT_LT(refit.odometry.turn_per_m, 0.0);
  // And the particle filter tracks it.
  const TrialOutcome pf = RunOne(Mrclam("simulated", 3, {{"duration_s", 300}}),
                                 {{"type", "particle"}, {"particles", 500}, {"recovery", "none"}});
  ASSERT_FALSE(pf.error) << pf.error_message;
  std::printf("  PF on simulated robot 3 (300 s): rmse %.4f m, nees_in95 %.3f\n",
              pf.Get(Metric::kPositionRmse), pf.Get(Metric::kNeesIn95));
  EXPECT_LE(pf.Get(Metric::kPositionRmse), 0.15);
  EXPECT_FALSE(pf.lost);
}

class MrclamJob : public testing::PlanFixture {};

TEST_F(MrclamJob, ResultsAreTheSameOnOneAndTwoThreads) {
  auto plan = TryPlan(R"({"version": 1, "scenario": {"robot": "planar", "source": {"type":
      "simulated", "format": "mrclam", "dataset": "utias-mrclam/dataset6", "subject": 2,
      "duration_s": 60}}, "trials": 3, "seed": 8, "filter": {"type": "particle", "particles": 200},
      "sweep": {"method": "list", "points": [{"filter.particles": 200}, {"filter": {"type": "ekf"}}]}})");
  ASSERT_TRUE(plan.ok()) << Describe(plan.error());
  auto run = [&](int threads) {
    RunOptions o;
    o.threads = threads;
    json j = json::parse(ResultToJson(RunJob(*plan, o)));
    j.erase("timing");
    j.erase("engine");
    for (auto& p : j["points"]) p.erase("timing");
    return j;
  };
  const json one = run(1);
  EXPECT_EQ(one["points"][0]["failures"]["errors"], 0);
  EXPECT_EQ(one["points"][1]["failures"]["errors"], 0);
  EXPECT_TRUE(one == run(2));
}

TEST_F(MrclamJob, BundledScenariosPlan) {
  for (const char* name : {"mrclam-recorded", "mrclam-sim"}) {
    auto plan = TryPlan(std::string(R"({"version": 1, "scenario": ")") + name +
                        R"(", "trials": 1, "filter": {"type": "ekf"}})");
    EXPECT_TRUE(plan.ok()) << name << ": " << (plan.ok() ? "" : Describe(plan.error()));
  }
}

}  // namespace
}  // namespace mcb
