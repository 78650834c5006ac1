// TemperingExponent (tempering.h) on a case with a known answer: N particles on a grid over
// [-4, 4] sigma of a unit Gaussian prior (weights ~ prior), weighed by a Gaussian likelihood of
// sigma r about 0. The ESS of prior x likelihood^phi falls with phi; the exponent returned keeps
// it at the target and the next larger step does not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mcb/robots/planar/resample.h"
#include "mcb/robots/planar/tempering.h"

namespace mcb {
namespace {

struct Case {
  Eigen::ArrayXd base, loglik;
};

Case Gaussian(int n, double r) {
  Case c;
  c.base.resize(n);
  c.loglik.resize(n);
  for (int i = 0; i < n; ++i) {
    const double x = -4.0 + 8.0 * i / (n - 1);
    c.base[i] = -0.5 * x * x;
    c.loglik[i] = -0.5 * (x - 2.0) * (x - 2.0) / (r * r);  // off-centre: 2 prior sigmas away
  }
  return c;
}

double Ess(const Case& c, double phi) {
  Eigen::ArrayXd w;
  return NormalizeWeights(c.base + phi * c.loglik, &w);
}

TEST(Tempering, ExponentKeepsTheEffectiveSampleSizeAtTheTarget) {
  const Case c = Gaussian(2001, 0.05);  // a likelihood 20x narrower than the prior
  Eigen::ArrayXd lw, w;
  const double target = 0.5 * Ess(c, 0.0);
  ASSERT_LT(Ess(c, 1.0), target);  // in one go the ESS falls below the target
  const double phi = TemperingExponent(c.base, c.loglik, 1.0, target, &lw, &w);
  EXPECT_GT(phi, 0.0);
  EXPECT_LT(phi, 1.0);
  EXPECT_GE(Ess(c, phi), target);
  EXPECT_LT(Ess(c, phi + 0x1p-7), target);  // the largest, to the bisection's resolution
  // max_phi is honoured, and returned whole when the target holds there.
  EXPECT_DOUBLE_EQ(TemperingExponent(c.base, c.loglik, 0.5 * phi, target, &lw, &w), 0.5 * phi);
}

TEST(Tempering, ExponentIsWholeWhenTheLikelihoodIsBroad) {
  const Case c = Gaussian(2001, 20.0);
  Eigen::ArrayXd lw, w;
  EXPECT_DOUBLE_EQ(TemperingExponent(c.base, c.loglik, 1.0, 0.5 * Ess(c, 0.0), &lw, &w), 1.0);
}

// The bisection decides on the screened comparison (TemperedEssAtLeast): the exponent equals the
// one a bisection on the exact ESS finds, bit for bit, over narrow and broad likelihoods,
// targets and remaining exponents, and when the target is exactly the ESS at a midpoint the
// bisection visits (there the exact ESS decides).
TEST(Tempering, ExponentIsTheExactBisectionsBitForBit) {
  auto reference = [](const Case& c, double max_phi, double target) {
    if (Ess(c, max_phi) >= target) return max_phi;
    double lo = 0.0, hi = max_phi;
    for (int i = 0; i < 8; ++i) {
      const double mid = 0.5 * (lo + hi);
      (Ess(c, mid) >= target ? lo : hi) = mid;
    }
    return std::max(lo, max_phi * 0x1p-8);
  };
  Eigen::ArrayXd lw, w;
  int cases = 0;
  for (int n : {37, 1000, 2001}) {
    for (double r : {0.02, 0.05, 0.2, 1.0}) {
      const Case c = Gaussian(n, r);
      for (double max_phi : {1.0, 0.6, 0.13}) {
        for (double fraction : {0.3, 0.5, 0.9}) {
          const double target = fraction * Ess(c, 0.0);
          EXPECT_EQ(TemperingExponent(c.base, c.loglik, max_phi, target, &lw, &w),
                    reference(c, max_phi, target))
              << n << " " << r << " " << max_phi << " " << fraction;
          ++cases;
        }
        for (double at : {0.5, 0.25, 0.375}) {  // midpoints of the first three bisection steps
          const double target = Ess(c, at * max_phi);
          EXPECT_EQ(TemperingExponent(c.base, c.loglik, max_phi, target, &lw, &w),
                    reference(c, max_phi, target))
              << n << " " << r << " " << max_phi << " at " << at;
        }
      }
    }
  }
  EXPECT_EQ(cases, 108);
}

}  // namespace
}  // namespace mcb
