// Calibration recovers known parameters from synthetic data with 20% gross outliers, for the
// robust linear/polynomial fit and the IR non-linear fit, with each outlier rule and method.
#include "mcb/robots/rail/calib/robust_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mcb/robots/rail/calib/outlier_rules.h"
#include "mcb/core/random.h"

namespace mcb {
namespace {

struct Data {
  std::vector<double> x, z;
  std::vector<bool> outlier;
};

// z = h(x) + N(0, (s0 + s1 x)^2), 20% replaced by uniform junk in [lo, hi].
Data Synthesise(RailCurve curve, const std::vector<double>& p, double x0, double x1, double s0,
                double s1, double lo, double hi, std::uint64_t seed) {
  Rng rng = MakeStream(seed, 0, Purpose::kData);
  Data d;
  for (int i = 0; i < 2000; ++i) {
    const double x = x0 + (x1 - x0) * i / 1999.0;
    const bool out = rng.Uniform() < 0.2;
    const double z = out ? rng.Uniform(lo, hi) : EvalRailCurve(curve, p, x) + (s0 + s1 * x) * rng.Normal();
    d.x.push_back(x);
    d.z.push_back(z);
    d.outlier.push_back(out);
  }
  return d;
}

TEST(RobustFit, IrlsRecoversALineUnder20PercentOutliers) {
  const Data d = Synthesise(RailCurve::kPolynomial, {-0.02, 0.99}, 0.1, 3.3, 0.002, 0.002, 0.0,
                            8.0, 1);
  const RobustFitResult f = RobustFitCurve(RailCurve::kPolynomial, d.x, d.z, {0, 1}, {});
  // 1600 inliers with sigma ~5 mm: the parameter standard errors are ~0.3 mm and ~0.2%.
  EXPECT_NEAR(f.params[0], -0.02, 0.002);
  EXPECT_NEAR(f.params[1], 0.99, 0.002);
  EXPECT_NEAR(f.sigma0, 0.002, 0.0007);
  EXPECT_NEAR(f.sigma1, 0.002, 0.0005);
  int caught = 0, outliers = 0;
  for (std::size_t i = 0; i < d.x.size(); ++i) {
    if (!d.outlier[i]) continue;
    ++outliers;
    caught += f.inlier[i] ? 0 : 1;
  }
  // Junk that lands within 3 sigma of the line cannot be told apart: a few percent.
  EXPECT_GT(caught, 0.95 * outliers);
}

TEST(RobustFit, IrlsRecoversAnInverseIrCurveUnder20PercentOutliers) {
  const std::vector<double> truth = {0.26, -0.01, 0.14, 0.03};
  const Data d = Synthesise(RailCurve::kInverse, truth, 0.1, 0.8, 0.05, 0.0, 0.0, 3.3, 2);
  const RobustFitResult f = RobustFitCurve(RailCurve::kInverse, d.x, d.z, {}, {});
  // Compare the curves (the parameters are correlated): within a fifth of one reading's noise
  // (0.01 V), or 2 mm in position where the curve is steep (near the wall).
  for (double x = 0.1; x <= 0.8; x += 0.05) {
    const double dz = EvalRailCurve(RailCurve::kInverse, f.params, x) -
                      EvalRailCurve(RailCurve::kInverse, truth, x);
    const double slope = EvalRailCurveSlope(RailCurve::kInverse, truth, x);
    EXPECT_LT(std::abs(dz), std::max(0.01, 0.002 * std::abs(slope))) << "x = " << x;
  }
  EXPECT_NEAR(f.params[0], truth[0], 0.02);
  EXPECT_NEAR(f.sigma0, 0.05, 0.005);
}

TEST(RobustFit, ReportsModifiedZWithGradientDescentRecoversALine) {
  const Data d = Synthesise(RailCurve::kPolynomial, {0.02, 0.98}, 0.3, 3.3, 0.004, 0.0, 0.0,
                            8.0, 3);
  RobustFitOptions o;
  o.rule = OutlierRule::kModifiedZ;
  o.method = FitMethod::kGradientDescent;
  const RobustFitResult report = RobustFitCurve(RailCurve::kPolynomial, d.x, d.z, {0, 1}, o);
  const RobustFitResult irls = RobustFitCurve(RailCurve::kPolynomial, d.x, d.z, {0, 1}, {});
  // 1600 inliers at sigma 4 mm: standard errors ~0.3 mm (offset) and 0.02% (slope); the
  // local modified z keeps junk within 3.5 MADs of a window, so allow it 3x the IRLS band.
  EXPECT_NEAR(report.params[0], 0.02, 0.003);
  EXPECT_NEAR(report.params[1], 0.98, 0.003);
  EXPECT_NEAR(irls.params[0], 0.02, 0.001);
  EXPECT_NEAR(irls.params[1], 0.98, 0.001);
}

TEST(RobustFit, GradientDescentRecoversAnInverseCurveWithoutOutliers) {
  const std::vector<double> truth = {0.26, -0.01, 0.14, 0.03};
  Data d = Synthesise(RailCurve::kInverse, truth, 0.1, 0.8, 0.02, 0.0, 0.0, 3.3, 4);
  std::vector<double> w(d.x.size());
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = d.outlier[i] ? 0.0 : 1.0;
  const auto lm = FitCurveLm(RailCurve::kInverse, d.x, d.z, w, InitialInverseParams(d.x, d.z, w));
  const auto gd = FitCurveGradientDescent(RailCurve::kInverse, d.x, d.z, w,
                                          InitialInverseParams(d.x, d.z, w));
  for (double x = 0.1; x <= 0.8; x += 0.1) {
    EXPECT_NEAR(EvalRailCurve(RailCurve::kInverse, lm.params, x),
                EvalRailCurve(RailCurve::kInverse, truth, x), 0.01);
    EXPECT_NEAR(EvalRailCurve(RailCurve::kInverse, gd.params, x),
                EvalRailCurve(RailCurve::kInverse, truth, x), 0.02);
  }
  EXPECT_LE(lm.cost, gd.cost * (1 + 1e-9));  // LM reaches at least the descent's minimum
}

TEST(OutlierRules, ModifiedZFlagsTheIglewiczHoaglinOutliers) {
  const std::vector<double> e = {0.0, 0.1, -0.1, 0.05, -0.05, 0.02, 5.0};
  const auto in = ModifiedZInliers(e);
  for (std::size_t i = 0; i + 1 < e.size(); ++i) EXPECT_TRUE(in[i]);
  EXPECT_FALSE(in.back());
  EXPECT_NEAR(MadSigma({1, 2, 3, 4, 100}), 1.4826, 1e-12);
  EXPECT_DOUBLE_EQ(HuberWeight(0.5), 1.0);
  EXPECT_DOUBLE_EQ(TukeyWeight(5.0), 0.0);
}

}  // namespace
}  // namespace mcb
