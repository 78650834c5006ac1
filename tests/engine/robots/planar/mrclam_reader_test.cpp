// The MRCLAM reader and the run built from it (mrclam_reader.h, mrclam_run.h), on small
// synthetic dataset directories the tests write themselves.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <string>

#include "mcb/core/angle.h"

#include "mcb/robots/planar/mrclam_noise_fit.h"
#include "mcb/robots/planar/mrclam_reader.h"
#include "mcb/robots/planar/mrclam_run.h"

namespace mcb {
namespace {

namespace fs = std::filesystem;

class MrclamFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mcb-mrclam-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    files_["Barcodes.dat"] = "# Subject #    Barcode #\n 1 5\n 2 14\n 6 63\n 7 18\n";
    files_["Landmark_Groundtruth.dat"] =
        "# Subject # x y sx sy\n 6 2.0 0.0 0.001 0.002\n 7 0.0 3.0 0.001 0.001\n";
    // Odometry: 1 m/s straight ahead, 10 Hz, with a repeated time at 100.2 (merged).
    files_["Robot1_Odometry.dat"] =
        "# Time v w\n100.0 1.0 0.0\n100.1 1.0 0.0\n100.2 0.5 0.0\n100.2 1.0 0.0\n100.3 1.0 0.0\n"
        "100.4 1.0 0.0\n";
    // Measurements: landmark 63 (subject 6) at 100.06 (nearest step 100.1), robot 14 (subject 2),
    // an unknown barcode, and one before the first odometry row.
    files_["Robot1_Measurement.dat"] =
        "# Time barcode r b\n99.0 63 2.0 0.0\n100.06 63 1.9 0.01\n100.06 14 3.0 0.2\n"
        "100.31 99 1.0 0.0\n100.31 18 3.1 1.5\n";
    // Truth: 100 Hz would be usual; here samples at 100.0, 100.2, then a 0.6 s gap to 100.8.
    files_["Robot1_Groundtruth.dat"] =
        "# Time x y heading\n99.9 0.0 0.0 3.1\n100.2 0.3 0.0 -3.1\n100.8 0.9 0.0 -3.1\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Write() {
    for (const auto& [name, text] : files_) std::ofstream(dir_ / name) << text;
  }
  Expected<MrclamRecording> Read() {
    Write();
    return ReadMrclamRecording(dir_, "ds", 1);
  }
  fs::path dir_;
  std::map<std::string, std::string> files_;
};

TEST_F(MrclamFiles, ReadsEveryFileAndMapsBarcodesToSubjects) {
  auto rec = Read();
  ASSERT_TRUE(rec.ok()) << Describe(rec.error());
  EXPECT_EQ(rec->subject_of_barcode.at(63), 6);
  EXPECT_EQ(rec->subject_of_barcode.at(14), 2);
  ASSERT_EQ(rec->landmarks.size(), 2u);
  EXPECT_DOUBLE_EQ(rec->landmarks[0].y_sigma_m, 0.002);
  EXPECT_EQ(rec->odometry.size(), 6u);
  EXPECT_EQ(rec->measurements.size(), 5u);
  EXPECT_EQ(rec->truth.size(), 3u);
  EXPECT_EQ(MrclamSubjects(dir_), std::vector<int>{1});
}

TEST_F(MrclamFiles, ANonNumberIsNamedWithFileLineAndColumn) {
  files_["Robot1_Odometry.dat"] = "# Time v w\n100.0 1.0 0.0\n100.1 fast 0.0\n";
  auto rec = Read();
  ASSERT_FALSE(rec.ok());
  EXPECT_EQ(rec.error().where, "ds/Robot1_Odometry.dat:3");
  EXPECT_NE(rec.error().message.find("'forward_velocity'"), std::string::npos) << rec.error().message;
  EXPECT_NE(rec.error().message.find("\"fast\""), std::string::npos);
}

TEST_F(MrclamFiles, AShortOrLongRowIsNamed) {
  files_["Robot1_Measurement.dat"] = "100.0 63 2.0\n";
  auto rec = Read();
  ASSERT_FALSE(rec.ok());
  EXPECT_EQ(rec.error().where, "ds/Robot1_Measurement.dat:1");
  EXPECT_NE(rec.error().message.find("'bearing' missing"), std::string::npos) << rec.error().message;
  files_["Robot1_Measurement.dat"] = "100.0 63 2.0 0.1 7\n";
  rec = Read();
  ASSERT_FALSE(rec.ok());
  EXPECT_NE(rec.error().message.find("found more"), std::string::npos) << rec.error().message;
}

TEST_F(MrclamFiles, DecreasingTimeAndBadValuesAreRejected) {
  files_["Robot1_Groundtruth.dat"] = "100.0 0 0 0\n# comment\n99.0 0 0 0\n";
  auto rec = Read();
  ASSERT_FALSE(rec.ok());
  EXPECT_EQ(rec.error().where, "ds/Robot1_Groundtruth.dat:3");
  EXPECT_NE(rec.error().message.find("decreases"), std::string::npos);
  SetUp();
  files_["Robot1_Measurement.dat"] = "100.0 63 -2.0 0.1\n";
  rec = Read();
  ASSERT_FALSE(rec.ok());
  EXPECT_NE(rec.error().message.find("'range' must be > 0"), std::string::npos);
  SetUp();
  files_["Barcodes.dat"] = "1 5\n2 5\n";
  rec = Read();
  ASSERT_FALSE(rec.ok());
  EXPECT_EQ(rec.error().where, "ds/Barcodes.dat:2");
  EXPECT_NE(rec.error().message.find("listed twice"), std::string::npos);
}

TEST_F(MrclamFiles, AMissingFileIsNamed) {
  Write();
  fs::remove(dir_ / "Landmark_Groundtruth.dat");
  auto rec = ReadMrclamRecording(dir_, "ds", 1);
  ASSERT_FALSE(rec.ok());
  EXPECT_EQ(rec.error().where, "ds/Landmark_Groundtruth.dat");
  EXPECT_TRUE(MrclamSubjects(dir_).size() == 1u);
  fs::remove(dir_ / "Robot1_Groundtruth.dat");
  EXPECT_TRUE(MrclamSubjects(dir_).empty());
}

TEST(MrclamTruth, InterpolatesInsideShortGapsOnlyAndTurnsTheShortWay) {
  const std::vector<MrclamTruthRow> truth = {
      {10.0, 0.0, 0.0, 3.0}, {10.2, 1.0, 2.0, -3.0}, {11.0, 2.0, 2.0, -3.0}};
  const auto mid = InterpolateTruth(truth, 10.1, 0.5);
  ASSERT_TRUE(mid.has_value());
  EXPECT_DOUBLE_EQ(mid->x_m, 0.5);
  EXPECT_DOUBLE_EQ(mid->y_m, 1.0);
  // 3.0 -> -3.0 the short way (through pi), not through 0.
  EXPECT_NEAR(std::abs(mid->heading_rad), std::numbers::pi, 1e-9);
  EXPECT_TRUE(InterpolateTruth(truth, 10.2, 0.5).has_value());  // on a sample
  EXPECT_FALSE(InterpolateTruth(truth, 10.5, 0.5).has_value());  // inside the 0.8 s gap
  EXPECT_TRUE(InterpolateTruth(truth, 10.5, 1.0).has_value());
  EXPECT_FALSE(InterpolateTruth(truth, 9.99, 0.5).has_value());  // before the span
  EXPECT_FALSE(InterpolateTruth(truth, 11.01, 0.5).has_value()); // after it
}

TEST_F(MrclamFiles, RunHasOneStepPerOdometryTimeVelocitiesAndNearestStepSightings) {
  auto rec = Read();
  ASSERT_TRUE(rec.ok()) << Describe(rec.error());
  MrclamRunStats stats;
  const PlanarRun run = BuildMrclamRun(*rec, MrclamRunOptions{}, &stats);
  EXPECT_EQ(run.odometry_kind, OdometryKind::kVelocity);
  EXPECT_EQ(run.sighting_kind, SightingKind::kRangeBearing);
  ASSERT_EQ(run.steps.size(), 5u);  // 100.2 appears twice: merged, the later row wins
  EXPECT_EQ(stats.odometry_rows_merged, 1u);
  EXPECT_DOUBLE_EQ(run.steps[2].odom_v_mps, 1.0);
  EXPECT_NEAR(run.steps[1].time_s, 0.1, 1e-9);
  // Dead reckoning from the first truth (at 100.0 interpolated: x 0.1, heading ~pi).
  EXPECT_NEAR(run.steps[0].reference.x_m, 0.1, 1e-9);
  EXPECT_NEAR(run.steps[0].odom.x_m, run.steps[0].reference.x_m, 1e-12);
  EXPECT_NEAR(run.steps[4].odom.x_m, 0.1 - 0.4, 1e-3);  // 1 m/s for 0.4 s along heading ~pi
  // Truth: steps at 100.0 .. 100.2 inside the short gaps; 100.3 and 100.4 in the 0.6 s gap.
  EXPECT_TRUE(run.steps[2].reference_valid);
  EXPECT_FALSE(run.steps[3].reference_valid);
  EXPECT_FALSE(run.steps[4].reference_valid);
  EXPECT_EQ(stats.steps_without_truth, 2u);
  // Sightings: landmark 6 on the nearest step (100.1), robot 2 left out, the unknown barcode
  // counted, the early one dropped, landmark 7 on step 100.3.
  EXPECT_EQ(stats.measurements_before_start, 1u);
  EXPECT_EQ(stats.robot_sightings_ignored, 1u);
  EXPECT_EQ(stats.unknown_barcodes, 1u);
  ASSERT_EQ(run.sightings.size(), 2u);
  EXPECT_EQ(run.steps[1].sighting_count, 1u);
  EXPECT_EQ(run.sightings[run.steps[1].first_sighting].id, 6);
  EXPECT_NEAR(run.sightings[0].x_m, 1.9 * std::cos(0.01), 1e-12);
  EXPECT_NEAR(run.sightings[0].y_m, 1.9 * std::sin(0.01), 1e-12);
  EXPECT_EQ(run.steps[3].sighting_count, 1u);
  EXPECT_EQ(run.sightings[run.steps[3].first_sighting].id, 7);
  // Kept when asked.
  MrclamRunOptions keep;
  keep.keep_robot_sightings = true;
  keep.truth_max_gap_s = 1.0;
  const PlanarRun with_robots = BuildMrclamRun(*rec, keep);
  EXPECT_EQ(with_robots.sightings.size(), 3u);
  EXPECT_TRUE(with_robots.steps[4].reference_valid);
}

TEST_F(MrclamFiles, LandmarksBecomeTheBeaconMap) {
  auto rec = Read();
  ASSERT_TRUE(rec.ok());
  const BeaconMap map = MrclamBeaconMap(*rec);
  ASSERT_EQ(map.beacons.size(), 2u);
  ASSERT_NE(map.Find(7), nullptr);
  EXPECT_DOUBLE_EQ(map.Find(7)->pose.y_m, 3.0);
  EXPECT_DOUBLE_EQ(map.Find(6)->covariance(1, 1), 0.002 * 0.002);
}


TEST(MrclamOdometryDelay, FindsTheLatencyOfTurnRatesThatLeadTheTruth) {
  // A robot turning at w(t) = 0.5 sin(0.7 t) (Vicon at 100 Hz); its odometry reports w(t + 0.2)
  // at 67 Hz: the velocities lead the motion by 0.2 s, as in MRCLAM dataset 6.
  MrclamRecording rec;
  double heading = 0.0;
  for (int i = 0; i <= 6000; ++i) {
    const double t = 0.01 * i;
    rec.truth.push_back({t, 0.0, 0.0, WrapAngle(heading)});
    heading += 0.01 * 0.5 * std::sin(0.7 * (t + 0.005));
  }
  for (double t = 0.0; t < 60.0; t += 0.015)
    rec.odometry.push_back({t, 0.1, 0.5 * std::sin(0.7 * (t + 0.2))});
  EXPECT_NEAR(FitMrclamOdometryDelay({&rec}), 0.2, 0.025);  // grid 0.01 s, hold 7 ms
  for (auto& row : rec.odometry) row.w_radps = 0.5 * std::sin(0.7 * row.time_s);
  EXPECT_NEAR(FitMrclamOdometryDelay({&rec}), 0.0, 0.025);
}

TEST(MrclamOdometryResponse, FindsTheDelayAndTheLagOfABaseFollowingItsCommands) {
  // Commanded turn rates that switch every 1.5 s between levels (67 Hz rows); the base (Vicon at
  // 100 Hz) follows the command 0.08 s later through a first-order lag of 0.12 s.
  MrclamRecording rec;
  auto command = [](double t) {
    const int k = static_cast<int>(std::floor(t / 1.5));
    return 0.4 * std::sin(1.7 * k) + 0.1 * std::sin(0.9 * t);
  };
  constexpr double kDelay = 0.08, kTau = 0.12, kH = 0.001;
  double heading = 0.0, w = command(0.0);
  for (int i = 0; i <= 60000; ++i) {  // 1 ms integration, Vicon every 10 ms
    const double t = kH * i;
    if (i % 10 == 0) rec.truth.push_back({t, 0.0, 0.0, WrapAngle(heading)});
    w += (1.0 - std::exp(-kH / kTau)) * (command(t - kDelay) - w);
    heading += kH * w;
  }
  for (double t = 0.0; t < 60.0; t += 0.015) rec.odometry.push_back({t, 0.1, command(t)});
  const MrclamOdometryResponse fit = FitMrclamOdometryResponse({&rec});
  EXPECT_NEAR(fit.delay_s, kDelay, 0.015);  // grid 0.01 s, rows held for up to 15 ms
  EXPECT_NEAR(fit.time_constant_s, kTau, 0.015);
  // The delay alone takes the lag for more delay (the lag's mean delay is its time constant).
  EXPECT_NEAR(FitMrclamOdometryDelay({&rec}), kDelay + kTau, 0.04);
  // A base without a lag: time constant 0 and the delay alone.
  rec.truth.clear();
  heading = 0.0;
  for (int i = 0; i <= 60000; ++i) {
    const double t = kH * i;
    if (i % 10 == 0) rec.truth.push_back({t, 0.0, 0.0, WrapAngle(heading)});
    heading += kH * command(t - 0.2);
  }
  const MrclamOdometryResponse pure = FitMrclamOdometryResponse({&rec});
  EXPECT_NEAR(pure.delay_s, 0.2, 0.015);
  EXPECT_LE(pure.time_constant_s, 0.02);
}

TEST(MrclamOdometryResponse, StepVelocitiesAreTheLagsMeanSoTheMotionIsItsIntegral) {
  // A command of 0 m/s, then 1 m/s and 0.5 rad/s from t = 1 s (rows at 67 Hz): with a time
  // constant tau the distance driven by time T > 1 is (T - 1) - tau (1 - exp(-(T - 1) / tau)).
  MrclamRecording rec;
  for (int i = 0; i <= 300; ++i) rec.truth.push_back({0.01 * i, 0.0, 0.0, 0.0});
  for (int i = 0; i < 200; ++i) {
    const double t = 0.015 * i;
    rec.odometry.push_back({t, t >= 1.0 ? 1.0 : 0.0, t >= 1.0 ? 0.5 : 0.0});
  }
  MrclamRunOptions options;
  options.odometry_time_constant_s = 0.1;
  const PlanarRun lagged = BuildMrclamRun(rec, options);
  const PlanarRun commanded = BuildMrclamRun(rec, MrclamRunOptions{});
  ASSERT_EQ(lagged.steps.size(), commanded.steps.size());
  double d = 0.0, turn = 0.0;
  const double t1 = rec.odometry[67].time_s;  // the first row of the new command
  for (std::size_t k = 0; k + 1 < lagged.steps.size(); ++k) {
    const double dt = lagged.steps[k + 1].time_s - lagged.steps[k].time_s;
    d += lagged.steps[k].odom_v_mps * dt;
    turn += lagged.steps[k].odom_w_radps * dt;
    EXPECT_EQ(commanded.steps[k].odom_v_mps, rec.odometry[k].v_mps);  // no lag: the command
    const double T = lagged.steps[k + 1].time_s - t1;
    if (T <= 0.0) continue;
    const double expected = T - 0.1 * (1.0 - std::exp(-T / 0.1));
    EXPECT_NEAR(d, expected, 1e-9) << "step " << k;
    EXPECT_NEAR(turn, 0.5 * expected, 1e-9) << "step " << k;
    EXPECT_EQ(lagged.steps[k].v_cmd_mps, lagged.steps[k].odom_v_mps);
  }
  EXPECT_GT(d, 1.0);  // reached the long-run speed
}

}  // namespace
}  // namespace mcb
