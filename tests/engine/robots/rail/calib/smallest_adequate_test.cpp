// The one-standard-error choice along a grid of candidates, on losses with known means.
#include "mcb/robots/rail/calib/smallest_adequate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mcb/core/random.h"

namespace mcb {
namespace {

// Losses of `candidates` rows over n samples: a shared sample-to-sample term (what makes the
// test paired) plus per-candidate noise, with the given mean excess per candidate.
std::vector<std::vector<double>> Losses(const std::vector<double>& excess, int n,
                                        std::uint64_t seed) {
  Rng rng = MakeStream(seed, 0, Purpose::kData);
  std::vector<double> shared(static_cast<std::size_t>(n));
  for (double& s : shared) s = 1.0 + rng.Normal();
  std::vector<std::vector<double>> losses;
  for (double e : excess) {
    auto& row = losses.emplace_back();
    for (double s : shared) row.push_back(s + e + 0.1 * rng.Normal());
  }
  return losses;
}

TEST(SmallestAdequate, KeepsTheSmallestCandidateThatIsNoWorse) {
  // Candidate 0 is clearly worse; 1 and 2 fit a little better than the one passed as best (3).
  const auto losses = Losses({0.5, -0.02, -0.02, 0.0}, 2000, 1);
  EXPECT_EQ(SmallestAdequate(losses, 3), 1);
}

TEST(SmallestAdequate, KeepsTheBestWhenEverySmallerCandidateIsWorse) {
  const auto losses = Losses({0.2, 0.1, 0.05, 0.0}, 4000, 2);
  EXPECT_EQ(SmallestAdequate(losses, 3), 3);
  EXPECT_EQ(SmallestAdequate(losses, 0), 0);
}

TEST(SmallestAdequate, CorrelatedDifferencesAreNotMistakenForAnEffect) {
  // Candidate 0 differs from the best by a slowly varying zero-mean error (AR(1), 0.98 per
  // sample): a test on single samples would call that significant about half the time; batch
  // means do not. Checked over several seeds.
  int kept = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    auto losses = Losses({0.0, 0.0}, 6000, 100 + seed);
    Rng rng = MakeStream(seed, 1, Purpose::kData);
    double ar = 0.0;
    for (double& v : losses[0]) {
      ar = 0.98 * ar + 0.2 * rng.Normal();
      v += ar;
    }
    kept += SmallestAdequate(losses, 1) == 0;
  }
  EXPECT_GE(kept, 14);  // adequate unless the batches happen to line up with the drift
}

TEST(SmallestAdequate, ComparesOnlySamplesBothCandidatesHave) {
  auto losses = Losses({-0.02, 0.0}, 2000, 3);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < 2000; k += 2) losses[0][k] = nan;
  EXPECT_EQ(SmallestAdequate(losses, 1), 0);
  for (std::size_t k = 1; k < 2000; k += 2) losses[0][k] += 1.0;  // the rest is worse
  EXPECT_EQ(SmallestAdequate(losses, 1), 1);
}

TEST(SmallestAdequate, TooFewSamplesKeepTheBest) {
  const auto losses = Losses({0.0, 0.0}, 30, 4);  // fewer than two per batch
  EXPECT_EQ(SmallestAdequate(losses, 1), 1);
}

}  // namespace
}  // namespace mcb
