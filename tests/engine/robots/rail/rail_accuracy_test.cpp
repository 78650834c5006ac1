// Accuracy and consistency targets of issue #2 on the recorded rail runs, through the same
// BuildRailPoint seam the runner uses, plus held-out checks (models fitted on other data).
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "robots/rail/rail_point.h"
#include "runner/point_builder.h"
#include "support/build_context.h"
#include "support/rail_filters.h"

namespace mcb {
namespace {

struct Point {
  TrialOutcome outcome;
  bool has_truth = false;
};

Point RunPoint(const nlohmann::json& scenario, const nlohmann::json& filter,
               std::uint64_t trial = 0) {
  auto point = BuildRailPoint(scenario, filter, testing::TestBuildContext());
  EXPECT_TRUE(point.ok()) << (point.ok() ? "" : Describe(point.error()));
  if (!point.ok()) return {};
  Point p{(*point)->Run(TrialContext{1, trial}, nullptr), (*point)->has_truth()};
  std::printf("    rmse %.4f p95 %.4f nees_in95 %.3f nees_mean %.3f rejected %.3f\n",
              p.outcome.Get(Metric::kPositionRmse), p.outcome.Get(Metric::kPositionP95),
              p.outcome.Get(Metric::kNeesIn95), p.outcome.Get(Metric::kNeesMean),
              p.outcome.Get(Metric::kRejectedFraction));
  return p;
}

nlohmann::json Recorded(const std::string& run) {
  return {{"robot", "rail"}, {"source", {{"type", "recorded"}, {"run", run}}}};
}
using testing::kRailEkf;

void ExpectTargets(const TrialOutcome& o) {
  EXPECT_LE(o.Get(Metric::kPositionRmse), 0.006);
  EXPECT_LE(o.Get(Metric::kPositionP95), 0.012);
  EXPECT_GE(o.Get(Metric::kNeesIn95), 0.85);
  EXPECT_LE(o.Get(Metric::kNeesIn95), 0.99);
  EXPECT_FALSE(o.lost);
}

TEST(RailAccuracy, Training1MeetsTargetsWithSonar1Ir3Ir4) {
  ExpectTargets(RunPoint(Recorded("enmt482/rail/training1.csv"), kRailEkf).outcome);
}

// The first half moves at 0.04 m/s only, the second up to 0.53 m/s: a lag or sensor delay the
// slow half cannot show (0.38 s fits it best, 0 as well) must not be extrapolated to the fast
// half, where a wrong 0.3 s lag runs 15 cm ahead (robots/rail/calib/smallest_adequate.h).
TEST(RailAccuracy, SecondHalfMeetsTargetsWithMotionFittedOnFirstHalf) {
  nlohmann::json s = Recorded("enmt482/rail/training1.csv");
  s["source"]["rows"] = {2410, 4819};
  s["source"]["motion_rows"] = {0, 2410};
  ExpectTargets(RunPoint(s, kRailEkf).outcome);
}

TEST(RailAccuracy, FirstHalfMeetsTargetsWithMotionFittedOnSecondHalf) {
  nlohmann::json s = Recorded("enmt482/rail/training1.csv");
  s["source"]["rows"] = {0, 2410};
  s["source"]["motion_rows"] = {2410, 4819};
  ExpectTargets(RunPoint(s, kRailEkf).outcome);
}

TEST(RailAccuracy, CalibrationRunMeetsTargetsWithSensorsFittedOnTraining1) {
  nlohmann::json s = Recorded("enmt482/rail/calibration.csv");
  s["source"]["calibration"] = "enmt482/rail/training1.csv";
  ExpectTargets(RunPoint(s, kRailEkf).outcome);
}

// The worst held-out split (training1 with the motion fitted on the calibration run): with the
// sensors' error correlation over position fitted on the calibration run, the filter is no
// longer optimistic there (nees_in95 0.894 -> 0.932 measured), at an RMSE cost (3.38 -> 5.13 mm
// measured, beyond the 4 mm target: scaling the variance discards the readings' information
// instead of estimating the shared error; README "Rail").
TEST(RailAccuracy, SensorCorrelationMakesTheWorstHeldOutSplitConsistent) {
  nlohmann::json s = Recorded("enmt482/rail/training1.csv");
  s["source"]["motion_training"] = "enmt482/rail/calibration.csv";
  nlohmann::json f = kRailEkf;
  f["sensor_error_state"] = false;
  const TrialOutcome independent = RunPoint(s, f).outcome;
  f.erase("sensor_error_state");  // sensor_correlation turns the default error states off
  f["sensor_correlation"] = true;
  const TrialOutcome correlated = RunPoint(s, f).outcome;
  EXPECT_LT(independent.Get(Metric::kNeesIn95), 0.92);
  EXPECT_GE(correlated.Get(Metric::kNeesIn95), 0.92);
  EXPECT_LE(correlated.Get(Metric::kNeesIn95), 0.97);
  EXPECT_LT(correlated.Get(Metric::kNeesMean), independent.Get(Metric::kNeesMean));
  EXPECT_LE(correlated.Get(Metric::kPositionRmse), 0.006);
}

// The same shared error as a state of the EKF (sensor_error_state, the default; rail_error_states.h), estimated
// and subtracted instead of discounted: on the two splits where the independent filter is most
// optimistic it is inside the band [0.92, 0.97] at RMSE <= 4 mm (measured: training1 with
// the motion fitted on the calibration run 0.894 -> 0.933 at 3.38 -> 3.56 mm; the calibration run
// with sensors and motion fitted on training1 0.908 -> 0.956 at 3.34 -> 3.31 mm; README "Rail").
TEST(RailAccuracy, SensorErrorStateKeepsTheMostOptimisticHeldOutSplitsInBandAndAccurate) {
  nlohmann::json worst = Recorded("enmt482/rail/training1.csv");
  worst["source"]["motion_training"] = "enmt482/rail/calibration.csv";
  nlohmann::json calib = Recorded("enmt482/rail/calibration.csv");
  calib["source"]["calibration"] = "enmt482/rail/training1.csv";
  nlohmann::json off = kRailEkf;
  off["sensor_error_state"] = false;
  for (const nlohmann::json& s : {worst, calib}) {
    const TrialOutcome independent = RunPoint(s, off).outcome;
    const TrialOutcome state = RunPoint(s, kRailEkf).outcome;
    EXPECT_LT(independent.Get(Metric::kNeesIn95), 0.92) << s.dump();
    EXPECT_GE(state.Get(Metric::kNeesIn95), 0.92) << s.dump();
    EXPECT_LE(state.Get(Metric::kNeesIn95), 0.97) << s.dump();
    EXPECT_LT(state.Get(Metric::kNeesMean), independent.Get(Metric::kNeesMean)) << s.dump();
    EXPECT_LE(state.Get(Metric::kPositionRmse), 0.004) << s.dump();
  }
}

TEST(RailAccuracy, DeadReckoningOnCommandsIsFarWorse) {
  nlohmann::json f = {{"type", "ekf"}, {"sensors", nlohmann::json::array()},
                      {"motion_model", "command"}, {"init_x_m", 0.1}, {"init_sigma_m", 0.01}};
  const TrialOutcome o = RunPoint(Recorded("enmt482/rail/training1.csv"), f).outcome;
  EXPECT_GE(o.Get(Metric::kPositionRmse), 0.1);
}

TEST(RailAccuracy, VariantsRunAndStayReasonable) {
  for (const char* fusion : {"sequential", "blue"}) {
    for (const char* motion : {"fitted", "report"}) {
      nlohmann::json f = kRailEkf;
      f["fusion"] = fusion;
      f["motion_model"] = motion;
      std::printf("  fusion %s motion %s\n", fusion, motion);
      const TrialOutcome o = RunPoint(Recorded("enmt482/rail/training1.csv"), f).outcome;
      EXPECT_LE(o.Get(Metric::kPositionRmse), 0.05) << fusion << " " << motion;
    }
  }
  {
    nlohmann::json f = kRailEkf;
    f["fit"] = "gradient_descent";
    std::printf("  outlier_rule irls fit gradient_descent\n");
    const TrialOutcome o = RunPoint(Recorded("enmt482/rail/training1.csv"), f).outcome;
    EXPECT_LE(o.Get(Metric::kPositionRmse), 0.01);
  }
  // The report's modified z-score leaves outliers in the sensor fits, which inflates sigma(x)
  // and biases h; what the comparison measures is how much worse it is. Here: it runs, stays
  // on the rail and beats dead reckoning (0.19 m) clearly.
  for (const char* fit : {"lm", "gradient_descent"}) {
    nlohmann::json f = kRailEkf;
    f["outlier_rule"] = "modified_z";
    f["fit"] = fit;
    std::printf("  outlier_rule modified_z fit %s\n", fit);
    const TrialOutcome o = RunPoint(Recorded("enmt482/rail/training1.csv"), f).outcome;
    EXPECT_FALSE(o.error);
    EXPECT_LE(o.Get(Metric::kPositionRmse), 0.12);
    EXPECT_LE(o.Get(Metric::kPositionMax), 1.0);  // bounded by the rail's ends
  }
}

TEST(RailAccuracy, TestRunWithoutTruthRunsWithoutAccuracyMetrics) {
  const Point p = RunPoint(Recorded("enmt482/rail/test.csv"), kRailEkf);
  EXPECT_FALSE(p.has_truth);
  EXPECT_TRUE(std::isnan(p.outcome.Get(Metric::kPositionRmse)));
  EXPECT_TRUE(std::isnan(p.outcome.Get(Metric::kNeesIn95)));
  EXPECT_FALSE(p.outcome.error);
  EXPECT_EQ(p.outcome.steps, 1904u);
  EXPECT_GT(p.outcome.Get(Metric::kNisMean), 0.0);
}

TEST(RailAccuracy, SimulatedSourceReachesASimilarRmse) {
  const nlohmann::json s = {{"robot", "rail"},
                            {"source", {{"type", "simulated"}, {"profile", "enmt482/rail/training1.csv"}}}};
  double sum = 0.0, in95 = 0.0;
  constexpr int kTrials = 10;
  for (int t = 0; t < kTrials; ++t) {
    const TrialOutcome o = RunPoint(s, kRailEkf, static_cast<std::uint64_t>(t)).outcome;
    sum += o.Get(Metric::kPositionRmse);
    in95 += o.Get(Metric::kNeesIn95);
  }
  // Recorded training1 gives about 3-5 mm; the simulated world from the same fitted models
  // should land in the same few-millimetre band (not the 0.1 m of a lost filter).
  EXPECT_LE(sum / kTrials, 0.008);
  EXPECT_GE(sum / kTrials, 0.001);
  EXPECT_GE(in95 / kTrials, 0.85);
}

}  // namespace
}  // namespace mcb
