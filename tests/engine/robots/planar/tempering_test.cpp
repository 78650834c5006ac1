// TemperingExponent (tempering.h) on a case with a known answer: N particles on a grid over
// [-4, 4] sigma of a unit Gaussian prior (weights ~ prior), weighed by a Gaussian likelihood of
// sigma r about 0. The ESS of prior x likelihood^phi falls with phi; the exponent returned keeps
// it at the target and the next larger step does not.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace mcb
