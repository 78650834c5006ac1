#include "mcb/stats/trial_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mcb/runner/trial.h"

namespace mcb {
namespace {

StepRecord Step(std::uint64_t k, double err, bool truth = true) {
  StepRecord r;
  r.step = k;
  r.has_truth = truth;
  r.position_error_m = truth ? err : kNaN;
  return r;
}

TEST(TrialMetrics, PositionErrorsGiveRmseMaeAndMax) {
  TrialMetricsBuilder b(LostRule{});
  for (double e : {0.3, 0.4, 0.0, 1.2}) b.Add(Step(0, e));
  b.Add(Step(9, 0.0, /*truth=*/false));  // no reference: left out
  const TrialOutcome o = b.Finish();
  EXPECT_NEAR(o.Get(Metric::kPositionRmse), std::sqrt((0.09 + 0.16 + 1.44) / 4), 1e-12);
  EXPECT_NEAR(o.Get(Metric::kPositionMae), 1.9 / 4, 1e-12);
  EXPECT_DOUBLE_EQ(o.Get(Metric::kPositionMax), 1.2);
  EXPECT_EQ(o.steps, 5u);
}

TEST(TrialMetrics, BoundAndEfficiencyUseTheStepsWithTruthAndABound) {
  TrialMetricsBuilder b(LostRule{});
  StepRecord r = Step(0, 0.3);
  r.bound_position_sigma_m = 0.1;
  b.Add(r);
  r = Step(1, 0.4);
  r.bound_position_sigma_m = 0.2;
  b.Add(r);
  b.Add(Step(2, 5.0));  // no bound here (after a kidnap): in position_rmse, not in efficiency
  r = Step(3, 0.0, /*truth=*/false);
  r.bound_position_sigma_m = 9.0;  // no truth: no error to compare
  b.Add(r);
  const TrialOutcome o = b.Finish();
  const double crlb = std::sqrt((0.01 + 0.04) / 2);
  EXPECT_NEAR(o.Get(Metric::kCrlbPositionRmse), crlb, 1e-15);
  EXPECT_NEAR(o.Get(Metric::kEfficiency), std::sqrt((0.09 + 0.16) / 2) / crlb, 1e-12);
  EXPECT_NEAR(o.Get(Metric::kPositionRmse), std::sqrt((0.09 + 0.16 + 25.0) / 3), 1e-12);
}

TEST(TrialMetrics, NoBoundLeavesTheBoundMetricsAbsent) {
  TrialMetricsBuilder b(LostRule{});
  for (double e : {0.3, 0.4}) b.Add(Step(0, e));
  const TrialOutcome o = b.Finish();
  EXPECT_TRUE(std::isnan(o.Get(Metric::kCrlbPositionRmse)));
  EXPECT_TRUE(std::isnan(o.Get(Metric::kEfficiency)));
}

TEST(TrialMetrics, NeesInsideBoundsCountsTheChiSquareInterval) {
  TrialMetricsBuilder b(LostRule{});
  // dof 1 bounds: [0.000982, 5.0239]. 3 of 4 inside.
  for (double nees : {0.5, 4.9, 6.0, 0.01}) {
    StepRecord r = Step(0, 0.1);
    r.nees = nees;
    r.nees_dof = 1;
    b.Add(r);
  }
  const TrialOutcome o = b.Finish();
  EXPECT_DOUBLE_EQ(o.Get(Metric::kNeesIn95), 0.75);
  EXPECT_NEAR(o.Get(Metric::kNeesMean), (0.5 + 4.9 + 6.0 + 0.01) / 4, 1e-12);
}

TEST(TrialMetrics, LostWhenTheTailErrorExceedsTheThreshold) {
  LostRule rule;
  rule.threshold_m = 1.0;
  rule.tail_steps = 2;
  TrialMetricsBuilder lost(rule), fine(rule);
  for (double e : {0.1, 0.1, 1.5, 1.5}) lost.Add(Step(0, e));
  for (double e : {3.0, 3.0, 0.2, 0.2}) fine.Add(Step(0, e));
  EXPECT_TRUE(lost.Finish().lost);
  EXPECT_EQ(lost.Finish().Get(Metric::kLost), 1.0);
  EXPECT_FALSE(fine.Finish().lost);
}

TEST(TrialMetrics, ConvergedStepIsWhereTheErrorStaysInsideTheBound) {
  LostRule rule;
  rule.converged_within_m = 0.5;
  TrialMetricsBuilder b(rule);
  const double errs[] = {5.0, 0.2, 0.9, 0.3, 0.1, 0.2};
  for (std::uint64_t k = 0; k < 6; ++k) b.Add(Step(10 + k, errs[k]));
  EXPECT_EQ(b.Finish().Get(Metric::kConvergedStep), 13.0);
  TrialMetricsBuilder never(rule);
  never.Add(Step(0, 2.0));
  EXPECT_TRUE(std::isnan(never.Finish().Get(Metric::kConvergedStep)));
}

// Global localisation: the NEES before convergence (a cloud spread over the map, its mean
// between modes) says nothing about the covariance once the robot is found; the converged mean
// starts at converged_step.
TEST(TrialMetrics, ConvergedNeesMeanStartsAtTheConvergedStep) {
  LostRule rule;
  rule.converged_within_m = 0.5;
  TrialMetricsBuilder b(rule);
  const double errs[] = {5.0, 0.2, 0.9, 0.3, 0.1, 0.2};
  const double nees[] = {3000.0, 3.0, 300.0, 1.5, 3.0, 4.5};  // per dof 1000, 1, 100, 0.5, 1, 1.5
  for (std::uint64_t k = 0; k < 6; ++k) {
    StepRecord r = Step(10 + k, errs[k]);
    r.nees = nees[k];
    r.nees_dof = 3;
    b.Add(r);
  }
  const TrialOutcome o = b.Finish();
  EXPECT_EQ(o.Get(Metric::kConvergedStep), 13.0);
  EXPECT_NEAR(o.Get(Metric::kNeesConvergedMean), 1.0, 1e-12);  // steps 13-15
  EXPECT_NEAR(o.Get(Metric::kNeesMean), 1104.0 / 6.0, 1e-9);
  TrialMetricsBuilder never(rule);
  never.Add(Step(0, 2.0));
  EXPECT_TRUE(std::isnan(never.Finish().Get(Metric::kNeesConvergedMean)));
}

TEST(TrialMetrics, NonFiniteErrorMarksTheTrialDivergedAndLost) {
  TrialMetricsBuilder b(LostRule{});
  b.Add(Step(0, 0.1));
  b.Add(Step(1, NAN));
  const TrialOutcome o = b.Finish();
  EXPECT_TRUE(o.diverged);
  EXPECT_TRUE(o.lost);
}

TEST(MetricNames, RoundTripAndUnknownIsCount) {
  for (int i = 0; i < kMetricCount; ++i) {
    const auto m = static_cast<Metric>(i);
    EXPECT_EQ(MetricFromName(MetricName(m)), m);
  }
  EXPECT_EQ(MetricFromName("position_rmsee"), Metric::kCount);
}

}  // namespace
}  // namespace mcb
