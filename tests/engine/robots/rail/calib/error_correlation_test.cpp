// FitErrorCorrelation: a known answer on a sensor whose error is a Gauss-Markov process in
// position plus white noise, and the variance scale's limits.
#include "mcb/robots/rail/calib/error_correlation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mcb/core/random.h"

namespace mcb {
namespace {

TEST(RailErrorCorrelation, RecoversTheFractionAndLengthOfAProcessInPosition) {
  RailSensorModel m;
  m.curve = RailCurve::kPolynomial;
  m.params = {0.0, 1.0};  // h(x) = x
  m.sigma0 = 0.002;
  m.sigma1 = 0.0;
  m.sigma_min = 1e-4;
  m.usable_lo_m = 0.0;
  m.usable_hi_m = 5.0;
  constexpr double kFraction = 0.3, kLength = 0.05;
  Rng rng = MakeStream(7, 0, Purpose::kWorld);
  std::vector<double> x, z;
  double pos = 0.2, dir = 1.0, g = rng.Normal();
  for (int k = 0; k < 30000; ++k) {
    const double step = 0.001 + 0.003 * rng.Uniform();  // 1-4 mm per sample
    if (pos + dir * step > 3.0 || pos + dir * step < 0.2) dir = -dir;
    pos += dir * step;
    const double r = std::exp(-step / kLength);
    g = r * g + std::sqrt(1.0 - r * r) * rng.Normal();
    const double u = std::sqrt(kFraction) * g + std::sqrt(1.0 - kFraction) * rng.Normal();
    x.push_back(pos);
    z.push_back(pos + m.sigma0 * u);
  }
  const ErrorCorrelation c = FitErrorCorrelation(m, x, z);
  EXPECT_NEAR(c.fraction, kFraction, 0.06);
  EXPECT_GT(c.length_m, kLength / 1.5);
  EXPECT_LT(c.length_m, kLength * 1.5);
  EXPECT_GT(c.pairs, 100000);
  // Independent errors: no correlation worth the name.
  for (double& v : z) v = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) z[k] = x[k] + m.sigma0 * rng.Normal();
  EXPECT_LT(FitErrorCorrelation(m, x, z).fraction, 0.03);
}

TEST(RailErrorCorrelation, VarianceScaleIsOneWithoutCorrelationAndGrowsAsReadingsCrowd) {
  EXPECT_EQ(CorrelatedReadingVarianceScale(0.0, 0.05, 0.001), 1.0);
  EXPECT_EQ(CorrelatedReadingVarianceScale(0.2, 0.0, 0.001), 1.0);
  // Far apart: independent; 1 mm apart with L = 5 cm: r = 0.980, 1 + 0.4 r / (1 - r) = 20.8.
  EXPECT_NEAR(CorrelatedReadingVarianceScale(0.2, 0.05, 1.0), 1.0, 1e-6);
  EXPECT_NEAR(CorrelatedReadingVarianceScale(0.2, 0.05, 0.001), 20.8, 0.1);
  EXPECT_GT(CorrelatedReadingVarianceScale(0.2, 0.05, 0.0), 1e6);  // a repeat: no information
}

}  // namespace
}  // namespace mcb
