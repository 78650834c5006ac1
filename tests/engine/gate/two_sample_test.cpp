#include "mcb/gate/two_sample.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mcb::gate {
namespace {

TEST(Welch, MatchesTheHandComputedInterval) {
  // a: mean 3, var 2.5 (n 5); b: mean 1, var 5/6 (n 4). se^2 = 0.5 + 5/24 = 17/24;
  // dof = (17/24)^2 / (0.5^2/4 + (5/24)^2/3) = 6.5188; StudentT975 takes the table value at
  // floor(dof) = 6, 2.446912 (conservative: a little wider than t(6.52) = 2.40).
  const std::vector<double> a{1, 2, 3, 4, 5}, b{0, 0.5, 1.5, 2.0};
  const MeanDifference d = Welch(a, b);
  EXPECT_DOUBLE_EQ(d.mean, 2.0);
  EXPECT_NEAR(d.dof, 6.5188, 1e-4);
  EXPECT_NEAR(d.ci95_hi - d.mean, 2.446912 * std::sqrt(17.0 / 24.0), 1e-9);
  EXPECT_NEAR(d.mean - d.ci95_lo, d.ci95_hi - d.mean, 1e-12);
}

TEST(Welch, ZeroSpreadOnBothSidesGivesAPointInterval) {
  const std::vector<double> a{1, 1, 1}, b{0, 0, 0, std::nan("")};
  const MeanDifference d = Welch(a, b);
  EXPECT_EQ(d.n_b, 3u);
  EXPECT_EQ(d.ci95_lo, 1.0);
  EXPECT_EQ(d.ci95_hi, 1.0);
}

TEST(MannWhitney, SeparatedSamplesGiveASmallPAndTiesGiveOne) {
  std::vector<double> low, high;
  for (int i = 0; i < 10; ++i) {
    low.push_back(i);
    high.push_back(100 + i);
  }
  // Exact two-sided p for complete separation at 10 vs 10 is 2 / C(20, 10) = 1.1e-5; the normal
  // approximation gives about 1.8e-4: both far below 0.01.
  EXPECT_LT(MannWhitneyP(high, low), 1e-3);
  EXPECT_GT(MannWhitneyP(low, low), 0.9);
  const std::vector<double> same(5, 2.0);
  EXPECT_EQ(MannWhitneyP(same, same), 1.0);
  EXPECT_TRUE(std::isnan(MannWhitneyP({}, same)));
}

}  // namespace
}  // namespace mcb::gate
