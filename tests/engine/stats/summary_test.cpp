#include "mcb/stats/summary.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "mcb/stats/chi_square.h"

namespace mcb {
namespace {

TEST(RunningMoments, EmptyAndSingleValueAreNaNWhereUndefined) {
  RunningMoments m;
  EXPECT_TRUE(std::isnan(m.mean()));
  m.Add(3.0);
  EXPECT_EQ(m.mean(), 3.0);
  EXPECT_TRUE(std::isnan(m.variance()));
}

TEST(RunningMoments, KeepsPrecisionWithALargeOffset) {
  // mean(x^2) - mean^2 loses everything here; Welford keeps the variance of {0, 1, 2} = 1.
  RunningMoments m;
  for (double x : {1e9, 1e9 + 1, 1e9 + 2}) m.Add(x);
  EXPECT_DOUBLE_EQ(m.variance(), 1.0);
}

TEST(Summarize, MatchesNumpyOnAKnownSample) {
  const std::vector<double> v = {4, 1, 3, 2, 5, NAN};
  const Summary s = Summarize(v);
  EXPECT_EQ(s.n, 5u);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(2.5));
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 5.0);
  EXPECT_DOUBLE_EQ(s.p50, 3.0);
  EXPECT_DOUBLE_EQ(s.p05, 1.2);   // numpy.percentile([1..5], 5)
  EXPECT_DOUBLE_EQ(s.p95, 4.8);
  const double half = 2.776445 * std::sqrt(2.5) / std::sqrt(5.0);  // t_{0.975}(4)
  EXPECT_NEAR(s.ci95_lo, 3.0 - half, 1e-5);
  EXPECT_NEAR(s.ci95_hi, 3.0 + half, 1e-5);
}

TEST(PercentileBySelection, GivesTheSortedPercentilesBits) {
  // Sizes 1..40 (lo == hi at the end, and between), ties (values on a coarse grid), every q of a
  // 0.05 grid plus 0.95 as the trial metrics ask it: bit for bit PercentileSorted of a sorted copy.
  std::uint64_t state = 88172645463325252ull;  // xorshift64: a fixed, varied sample
  auto next = [&] {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
  };
  int compared = 0;
  for (std::size_t n = 1; n <= 40; ++n) {
    std::vector<double> v(n);
    for (double& x : v) x = static_cast<double>(next() % 17) * 0.125 + (next() % 3 == 0 ? 1e-9 : 0.0);
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    for (int i = 0; i <= 21; ++i) {
      const double q = i == 21 ? 0.95 : 0.05 * i;
      std::vector<double> work = v;
      const double got = PercentileBySelection(work, q);
      const double want = PercentileSorted(sorted, q);
      EXPECT_EQ(got, want) << "n " << n << " q " << q;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 40 * 22);
}

TEST(Summarize, NoValuesGivesNaNEverywhere) {
  const std::vector<double> v = {NAN, NAN};
  const Summary s = Summarize(v);
  EXPECT_EQ(s.n, 0u);
  EXPECT_TRUE(std::isnan(s.mean));
  EXPECT_TRUE(std::isnan(s.p95));
}

TEST(ChiSquare, QuantilesMatchTables) {
  EXPECT_NEAR(ChiSquareQuantile(0.975, 1), 5.023886, 1e-5);
  EXPECT_NEAR(ChiSquareQuantile(0.025, 1), 0.000982069, 1e-8);
  EXPECT_NEAR(ChiSquareQuantile(0.975, 2), 7.377759, 1e-5);
  EXPECT_NEAR(ChiSquareQuantile(0.025, 3), 0.2157953, 1e-6);
  EXPECT_NEAR(ChiSquareQuantile(0.975, 3), 9.348404, 1e-5);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 6), 12.59159, 1e-4);
}

TEST(StudentT, MatchesTablesAndApproachesTheNormal) {
  EXPECT_NEAR(StudentT975(1), 12.7062, 1e-4);
  EXPECT_NEAR(StudentT975(10), 2.228139, 1e-6);
  EXPECT_NEAR(StudentT975(40), 2.021075, 1e-5);
  EXPECT_NEAR(StudentT975(120), 1.979930, 1e-5);
  EXPECT_NEAR(StudentT975(1e7), 1.959964, 1e-5);
}

}  // namespace
}  // namespace mcb
