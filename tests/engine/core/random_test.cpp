#include "mcb/core/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mcb {
namespace {

TEST(Philox4x64, MatchesRandom123KnownAnswerVectors) {
  // Known-answer tests from Random123's kat_vectors (philox4x64_10).
  const auto zero = Philox4x64({0, 0, 0, 0}, {0, 0});
  EXPECT_EQ(zero[0], 0x16554d9eca36314cULL);
  EXPECT_EQ(zero[1], 0xdb20fe9d672d0fdcULL);
  EXPECT_EQ(zero[2], 0xd7e772cee186176bULL);
  EXPECT_EQ(zero[3], 0x7e68b68aec7ba23bULL);
  const auto pi = Philox4x64({0x243f6a8885a308d3ULL, 0x13198a2e03707344ULL, 0xa4093822299f31d0ULL,
                              0x082efa98ec4e6c89ULL},
                             {0x452821e638d01377ULL, 0xbe5466cf34e90c6cULL});
  EXPECT_EQ(pi[0], 0xa528f45403e61d95ULL);
  EXPECT_EQ(pi[1], 0x38c72dbd566e9788ULL);
  EXPECT_EQ(pi[2], 0xa5a1610e72fd18b5ULL);
  EXPECT_EQ(pi[3], 0x57bd43b5e52b7fe6ULL);
}

TEST(Rng, SameKeyGivesSameSequenceAndPurposesDiffer) {
  Rng a = MakeStream(7, 3, Purpose::kWorld);
  Rng b = MakeStream(7, 3, Purpose::kWorld);
  Rng c = MakeStream(7, 3, Purpose::kFilter);
  Rng d = MakeStream(7, 4, Purpose::kWorld);
  int same_c = 0, same_d = 0;
  for (int i = 0; i < 1000; ++i) {
    const auto x = a.NextU64();
    EXPECT_EQ(x, b.NextU64());
    same_c += x == c.NextU64();
    same_d += x == d.NextU64();
  }
  EXPECT_EQ(same_c, 0);
  EXPECT_EQ(same_d, 0);
}

// FillU64 is NextU64 in bulk: for every start offset inside a block and every length, the same
// words, and the stream continues from the same place.
TEST(Rng, FillU64GivesTheWordsOfNextU64AndLeavesTheSamePosition) {
  for (int skip = 0; skip < 5; ++skip) {
    for (std::size_t n : {0u, 1u, 3u, 4u, 5u, 8u, 13u, 64u, 1001u}) {
      Rng a = MakeStream(11, 2, Purpose::kFilter);
      Rng b = a;
      for (int i = 0; i < skip; ++i) EXPECT_EQ(a.NextU64(), b.NextU64());
      std::vector<std::uint64_t> bulk(n);
      a.FillU64(bulk.data(), n);
      for (std::size_t i = 0; i < n; ++i)
        ASSERT_EQ(bulk[i], b.NextU64()) << skip << " " << n << " " << i;
      for (int i = 0; i < 6; ++i) EXPECT_EQ(a.NextU64(), b.NextU64());
    }
  }
}

TEST(Rng, UniformAndNormalHaveTheRightMoments) {
  // 200000 draws: standard error of the mean is 1/sqrt(12 n) = 6.5e-4 for the uniform and
  // 2.2e-3 for the normal; bounds of 5 standard errors make a false failure very unlikely.
  Rng rng = MakeStream(1, 0, Purpose::kFilter);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0, sn4 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    const double z = rng.Normal();
    sn += z;
    sn2 += z * z;
    sn4 += z * z * z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 5 * 6.5e-4);
  EXPECT_NEAR(sn / n, 0.0, 5 * 2.3e-3);
  EXPECT_NEAR(sn2 / n, 1.0, 5 * 3.2e-3);   // var(z^2) = 2
  EXPECT_NEAR(sn4 / n, 3.0, 5 * 0.022);    // var(z^4) = 96
}

TEST(Rng, BelowIsUniformOverSmallRanges) {
  Rng rng = MakeStream(2, 0, Purpose::kFilter);
  std::vector<int> counts(7, 0);
  const int n = 70000;
  for (int i = 0; i < n; ++i) {
    const auto k = rng.Below(7);
    ASSERT_LT(k, 7u);
    ++counts[k];
  }
  for (int c : counts) EXPECT_NEAR(c, n / 7.0, 5 * std::sqrt(n / 7.0));
}

}  // namespace
}  // namespace mcb
