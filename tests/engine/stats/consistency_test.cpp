// The consistency tests (stats/consistency.h) on cases whose verdict is known.
#include "mcb/stats/consistency.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mcb/core/random.h"
#include "mcb/stats/chi_square.h"

namespace mcb {
namespace {

TEST(ChiSquareMeanInterval, MatchesTabulatedQuantiles) {
  // chi2(100): 2.5% 74.2219, 97.5% 129.5612 (standard tables).
  const MeanPerDofInterval i = ChiSquareMeanInterval95(100);
  EXPECT_NEAR(i.lo, 0.742219, 1e-5);
  EXPECT_NEAR(i.hi, 1.295612, 1e-5);
  // chi2(1): 0.000982069, 5.023886.
  EXPECT_NEAR(ChiSquareMeanInterval95(1).hi, 5.023886, 1e-5);
}

TEST(ChiSquareMeanInterval, WilsonHilfertyJoinsTheExactQuantilesAt200Dof) {
  // 200 dof is exact, 201 is Wilson-Hilferty: the two must agree to the approximation's error.
  const MeanPerDofInterval a = ChiSquareMeanInterval95(200), b = ChiSquareMeanInterval95(201);
  EXPECT_NEAR(a.lo, b.lo, 2e-3);
  EXPECT_NEAR(a.hi, b.hi, 2e-3);
  // Large dof: the interval shrinks like 1 +- 1.96 sqrt(2 / dof).
  const MeanPerDofInterval big = ChiSquareMeanInterval95(1'000'000);
  EXPECT_NEAR(big.hi - 1.0, 1.96 * std::sqrt(2e-6), 1e-5);
  EXPECT_NEAR(1.0 - big.lo, 1.96 * std::sqrt(2e-6), 1e-5);
}

TEST(TestMeanPerDof, VerdictFollowsTheInterval) {
  EXPECT_EQ(TestMeanPerDof(1.0, 300).verdict, Verdict::kConsistent);
  EXPECT_EQ(TestMeanPerDof(1.3, 300).verdict, Verdict::kOptimistic);
  EXPECT_EQ(TestMeanPerDof(0.7, 300).verdict, Verdict::kPessimistic);
  EXPECT_EQ(TestMeanPerDof(kNaN, 300).verdict, Verdict::kNone);
  EXPECT_EQ(TestMeanPerDof(1.0, 0).verdict, Verdict::kNone);
  EXPECT_EQ(VerdictName(Verdict::kOptimistic), "optimistic");
}

TEST(StepNeesSums, AddsTrialsPerStepAndMergesExactly) {
  TrialOutcome a, b;
  a.metrics[static_cast<int>(Metric::kNeesDof)] = 3;
  b.metrics[static_cast<int>(Metric::kNeesDof)] = 3;
  a.nees_stride = b.nees_stride = 2;
  a.nees_micro = {1'000'000, -1, 3'000'000};  // steps 0, 2 (none), 4
  b.nees_micro = {2'000'000, 500'000, -1};
  StepNeesSums one;
  one.Add(a);
  one.Add(b);
  StepNeesSums left, right;
  left.Add(a);
  right.Add(b);
  left.Merge(right);
  ASSERT_EQ(one.steps.size(), 3u);
  EXPECT_EQ(one.steps.at(0).sum_micro, 3'000'000);
  EXPECT_EQ(one.steps.at(0).trials, 2u);
  EXPECT_EQ(one.steps.at(2).trials, 1u);
  EXPECT_EQ(one.steps.at(4).sum_micro, 3'000'000);
  EXPECT_EQ(left.steps.at(0).sum_micro, one.steps.at(0).sum_micro);
  EXPECT_EQ(left.steps.at(4).trials, one.steps.at(4).trials);
  EXPECT_EQ(left.dof, 3);
  // Step 0: ANEES 1.5 over 2 trials x 3 dof = chi2(6)/6 in [0.206, 2.408]: inside. Step 2:
  // 0.5 over chi2(3)/3 in [0.072, 3.116]: inside. Step 4: 3.0 over chi2(3)/3: inside.
  const StepNeesTest t = TestSteps(one);
  EXPECT_EQ(t.steps, 3u);
  EXPECT_EQ(t.inside, 3u);
}

// A scalar random walk observed directly (the textbook linear-Gaussian case):
//   x_k = x_{k-1} + w, w ~ N(0, q);  z_k = x_k + v, v ~ N(0, r);  x_0 ~ N(0, p0).
// The Kalman filter (Thrun et al. 2005, Table 3.1) runs with q_filter, r_filter.
struct ScalarCase {
  double q = 1.0, r = 1.0, p0 = 1.0;
  double q_filter = 1.0, r_filter = 1.0;
  int steps = 200;
  int trials = 100;
  // > 0: the errors are taken against a reference x + u, u ~ N(0, reference_sigma^2) (a recorded
  // run's reference is not truth), with nees_reference against p + reference_sigma^2.
  double reference_sigma = 0.0;
};

PointConsistency RunScalarKalman(const ScalarCase& c, std::uint64_t seed) {
  std::vector<TrialOutcome> outcomes;
  StepNeesSums sums;
  for (int t = 0; t < c.trials; ++t) {
    Rng world = MakeStream(seed, static_cast<std::uint64_t>(t), Purpose::kWorld);
    Rng reference = MakeStream(seed, static_cast<std::uint64_t>(t), Purpose::kData);
    double x = world.Normal(0.0, std::sqrt(c.p0)), xe = 0.0, p = c.p0;
    TrialMetricsBuilder b(LostRule{1e9, 1, 1e9});
    for (int k = 0; k < c.steps; ++k) {
      StepRecord r;
      r.step = static_cast<std::uint64_t>(k);
      if (k > 0) {
        x += world.Normal(0.0, std::sqrt(c.q));
        p += c.q_filter;
      }
      const double z = x + world.Normal(0.0, std::sqrt(c.r));
      const double s = p + c.r_filter, v = z - xe, gain = p / s;
      r.nis = v * v / s;
      r.nis_dof = 1;
      xe += gain * v;
      p *= 1.0 - gain;
      r.has_truth = true;
      const double xr = c.reference_sigma > 0.0 ? x + reference.Normal(0.0, c.reference_sigma) : x;
      r.position_error_m = std::fabs(xe - xr);
      r.nees = (xe - xr) * (xe - xr) / p;
      r.nees_dof = 1;
      if (c.reference_sigma > 0.0)
        r.nees_reference = (xe - xr) * (xe - xr) / (p + c.reference_sigma * c.reference_sigma);
      b.Add(r);
    }
    outcomes.push_back(b.Finish());
    sums.Add(outcomes.back());
  }
  return TestPoint(outcomes, sums);
}

// Steady state with q = r = 1 (Riccati): the matched filter's P = 0.618; R x 4 gives P = 1.56
// against an actual error variance of 0.83 (ANEES about 0.53), Q / 4 gives P = 0.39 against
// 0.83 (ANEES about 2.1). The 95% interval for 100 trials of 1 dof is [0.74, 1.30], so both
// are far outside it; the matched filter lands inside with probability 0.95 by construction
// (seed 7 does, with ANEES printed on failure).
TEST(ScalarKalmanConsistency, MatchedFilterIsJudgedConsistent) {
  const PointConsistency c = RunScalarKalman(ScalarCase{}, 7);
  EXPECT_EQ(c.nees.verdict, Verdict::kConsistent) << "ANEES " << c.nees.mean_per_dof;
  EXPECT_EQ(c.nees.dof, 100u);
  EXPECT_EQ(c.nis.verdict, Verdict::kConsistent) << "ANIS " << c.nis.mean_per_dof;
  EXPECT_EQ(c.nis.dof, 100u * 200u);
  EXPECT_TRUE(c.whiteness.white) << "autocorr " << c.whiteness.autocorr << " bound "
                                 << c.whiteness.bound95;
  // 200 steps, each inside with probability 0.95: 0.95 +- 3 x 0.015.
  EXPECT_EQ(c.steps.steps, 200u);
  EXPECT_GE(c.steps.fraction, 0.90);
}

TEST(ScalarKalmanConsistency, MeasurementNoiseTimesFourIsJudgedPessimistic) {
  ScalarCase sc;
  sc.r_filter = 4.0;
  const PointConsistency c = RunScalarKalman(sc, 7);
  EXPECT_EQ(c.nees.verdict, Verdict::kPessimistic) << "ANEES " << c.nees.mean_per_dof;
  EXPECT_NEAR(c.nees.mean_per_dof, 0.53, 0.08);
  EXPECT_EQ(c.nis.verdict, Verdict::kPessimistic) << "ANIS " << c.nis.mean_per_dof;
  EXPECT_LT(c.steps.fraction, 0.2);
}

TEST(ScalarKalmanConsistency, ProcessNoiseOverFourIsJudgedOptimistic) {
  ScalarCase sc;
  sc.q_filter = 0.25;
  const PointConsistency c = RunScalarKalman(sc, 7);
  EXPECT_EQ(c.nees.verdict, Verdict::kOptimistic) << "ANEES " << c.nees.mean_per_dof;
  EXPECT_NEAR(c.nees.mean_per_dof, 2.1, 0.3);
  EXPECT_EQ(c.nis.verdict, Verdict::kOptimistic) << "ANIS " << c.nis.mean_per_dof;
  // Too little process noise makes the filter lag: its innovations are correlated over time.
  EXPECT_FALSE(c.whiteness.white) << "autocorr " << c.whiteness.autocorr;
  EXPECT_GT(c.whiteness.autocorr, 0.0);
  EXPECT_LT(c.steps.fraction, 0.2);
}

// Against a reference with errors of its own (sigma 0.8, variance 0.64 beside P = 0.618) the
// matched filter looks optimistic (ANEES about (0.618 + 0.64) / 0.618 = 2.0); with the
// reference's variance added to P the test judges it consistent again. Without a reference
// error there is no reference test at all.
TEST(ScalarKalmanConsistency, AReferenceWithErrorsIsJudgedWithItsCovarianceAdded) {
  ScalarCase sc;
  sc.reference_sigma = 0.8;
  const PointConsistency c = RunScalarKalman(sc, 7);
  EXPECT_EQ(c.nees.verdict, Verdict::kOptimistic) << "ANEES " << c.nees.mean_per_dof;
  EXPECT_NEAR(c.nees.mean_per_dof, 2.0, 0.3);
  EXPECT_EQ(c.nees_reference.verdict, Verdict::kConsistent) << "ANEES " << c.nees_reference.mean_per_dof;
  EXPECT_EQ(c.nees_reference.samples, 100u);
  EXPECT_EQ(c.nees_reference.dof, 100u);
  EXPECT_EQ(RunScalarKalman(ScalarCase{}, 7).nees_reference.verdict, Verdict::kNone);
}

}  // namespace
}  // namespace mcb
