// The particle filter's and the rail world's normal generator (FillStandardNormal and its
// one-at-a-time form ZigguratNormals, core/ziggurat.cpp) against the normal
// distribution: Kolmogorov-Smirnov and chi-square goodness of fit, the far tail, no correlation
// between neighbouring draws (the two halves of a word, across the bulk and the fix-ups), and
// every length around the bulk chunk. Fixed seeds; each bound states its false-failure rate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "mcb/core/random.h"
#include "mcb/core/ziggurat.h"

namespace mcb {
namespace {

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

std::vector<double> Draw(std::size_t n, std::uint64_t seed) {
  std::vector<double> z(n);
  Rng rng = MakeStream(seed, 0, Purpose::kFilter);
  FillStandardNormal(rng, z.data(), n);
  return z;
}

// n = 1e6: the KS statistic sqrt(n) D exceeds 1.95 with probability 0.001 under the null
// (Kolmogorov distribution); a biased table or a mis-scaled u moves it far beyond.
TEST(Ziggurat, KolmogorovSmirnovAgainstTheNormalCdf) {
  std::vector<double> z = Draw(1000000, 21);
  std::sort(z.begin(), z.end());
  const double n = static_cast<double>(z.size());
  double d = 0.0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    const double f = NormalCdf(z[i]);
    d = std::max({d, f - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - f});
  }
  EXPECT_LT(std::sqrt(n) * d, 1.95);
}

// 42 bins: width 0.2 on [-4, 4] plus the two tails. Under the null the statistic is chi-square
// with 41 degrees of freedom: its 0.999 quantile is 74.7.
TEST(Ziggurat, ChiSquareOverBinsOfWidthPointTwo) {
  const std::vector<double> z = Draw(1000000, 22);
  std::vector<double> counts(42, 0.0);
  for (double v : z) {
    const int bin =
        v < -4.0 ? 0 : (v >= 4.0 ? 41 : 1 + static_cast<int>(std::floor((v + 4.0) / 0.2)));
    counts[static_cast<std::size_t>(std::clamp(bin, 0, 41))] += 1.0;
  }
  double chi2 = 0.0;
  for (int b = 0; b < 42; ++b) {
    const double lo = b == 0 ? -INFINITY : -4.0 + 0.2 * (b - 1);
    const double hi = b == 41 ? INFINITY : -4.0 + 0.2 * b;
    const double expected = static_cast<double>(z.size()) * (NormalCdf(hi) - NormalCdf(lo));
    chi2 += (counts[static_cast<std::size_t>(b)] - expected) *
            (counts[static_cast<std::size_t>(b)] - expected) / expected;
  }
  EXPECT_LT(chi2, 74.7);
}

// Beyond 4 (the tail algorithm's region, past the base block at 3.44): P = 6.33e-5 two-sided,
// 127 expected in 2e6 draws, standard deviation 11; bound 5 sigma.
TEST(Ziggurat, FarTailHasItsNormalMass) {
  const std::vector<double> z = Draw(2000000, 23);
  const double far = static_cast<double>(
      std::count_if(z.begin(), z.end(), [](double v) { return std::abs(v) > 4.0; }));
  const double expected = 2e6 * 2.0 * (1.0 - NormalCdf(4.0));
  EXPECT_NEAR(far, expected, 5.0 * std::sqrt(expected));
}

// Lag-1 and lag-2 correlation (lag 1 pairs the two halves of a word): standard error 1/sqrt(n)
// = 1e-3 at n = 1e6; bound 5 standard errors.
TEST(Ziggurat, NeighbouringDrawsAreUncorrelated) {
  const std::vector<double> z = Draw(1000000, 24);
  for (std::size_t lag : {1u, 2u}) {
    double sum = 0.0;
    for (std::size_t i = 0; i + lag < z.size(); ++i) sum += z[i] * z[i + lag];
    EXPECT_NEAR(sum / static_cast<double>(z.size() - lag), 0.0, 5e-3) << "lag " << lag;
  }
}

// Lengths around the 512-candidate chunk and odd lengths: finite values, and the same stream
// state and length give the same values and leave the stream in the same place.
TEST(Ziggurat, EveryLengthIsDeterministicAndFinite) {
  for (std::size_t n : {0u, 1u, 2u, 3u, 511u, 512u, 513u, 1024u, 1025u, 3001u}) {
    Rng a = MakeStream(25, n, Purpose::kFilter);
    Rng b = a;
    std::vector<double> za(n + 1, 7.0), zb(n + 1, 7.0);
    FillStandardNormal(a, za.data(), n);
    FillStandardNormal(b, zb.data(), n);
    EXPECT_EQ(za, zb) << n;
    EXPECT_EQ(za[n], 7.0) << "wrote past the end, n = " << n;
    for (std::size_t i = 0; i < n; ++i) ASSERT_TRUE(std::isfinite(za[i])) << n << " " << i;
    EXPECT_EQ(a.NextU64(), b.NextU64()) << n;
  }
}

// One at a time (the rail world's form): exactly the values of FillStandardNormal in blocks of
// 256 from the same stream, across block ends, so a draw does not depend on how many follow.
TEST(Ziggurat, OneAtATimeAreTheBulkDrawsInBlocksOf256) {
  Rng bulk = MakeStream(26, 0, Purpose::kWorld);
  std::vector<double> blocks(3 * 256);
  for (std::size_t b = 0; b < 3; ++b) FillStandardNormal(bulk, blocks.data() + 256 * b, 256);
  ZigguratNormals normal(MakeStream(26, 0, Purpose::kWorld));
  for (std::size_t i = 0; i < 700; ++i) ASSERT_EQ(normal.Next(), blocks[i]) << i;
  // A single bulk fill of 768 is a different split of the same stream (its rejections are
  // finished after each 512-candidate chunk), so the block size is part of the definition.
  Rng whole = MakeStream(26, 0, Purpose::kWorld);
  std::vector<double> one(3 * 256);
  FillStandardNormal(whole, one.data(), one.size());
  EXPECT_NE(one, blocks);
}

}  // namespace
}  // namespace mcb
