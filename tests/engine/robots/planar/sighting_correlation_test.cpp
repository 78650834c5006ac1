// Serially correlated sightings (sighting_correlation.h): the inflation's values, the memory per
// landmark, and a Monte Carlo check that a stream weighed with the inflated variances claims the
// variance its weighted mean really has (where weighing it as independent claims far too little).
#include "mcb/robots/planar/sighting_correlation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "mcb/core/random.h"

namespace mcb {
namespace {

TEST(SightingCorrelation, InflationIsOneWhenOffOrLongAfterAndGrowsAsTheGapShrinks) {
  EXPECT_EQ(CorrelationInflation(0.0, 5.0, 0.01), 1.0);
  EXPECT_NEAR(CorrelationInflation(0.8, 5.0, 1e4), 1.0, 1e-12);
  const double q = std::exp(-0.5);  // fraction 0.5, time 2 s, gap 1 s
  EXPECT_NEAR(CorrelationInflation(0.5, 2.0, 1.0), 1.0 + 2.0 * 0.5 * q / (1.0 - q), 1e-12);
  EXPECT_GT(CorrelationInflation(0.5, 2.0, 0.1), CorrelationInflation(0.5, 2.0, 1.0));
  EXPECT_EQ(CorrelationInflation(0.5, 2.0, 0.0), 1e6);  // a repeat at the same time
}

TEST(SightingCorrelation, MemoryIsPerLandmarkAndTheFirstSightingCountsInFull) {
  const SightingCorrelation c{0.9, 8.0, 0.4, 12.0};
  SightingMemory memory;
  VarianceFactors f = memory.Next(c, 7, 10.0);
  EXPECT_EQ(f.range, 1.0);
  EXPECT_EQ(f.bearing, 1.0);
  f = memory.Next(c, 9, 10.5);  // another landmark: its own first sighting
  EXPECT_EQ(f.range, 1.0);
  f = memory.Next(c, 7, 11.0);
  EXPECT_NEAR(f.range, CorrelationInflation(0.9, 8.0, 1.0), 1e-12);
  EXPECT_NEAR(f.bearing, CorrelationInflation(0.4, 12.0, 1.0), 1e-12);
  f = memory.Next(c, 7, 11.25);  // the gap is since the last sighting of landmark 7
  EXPECT_NEAR(f.range, CorrelationInflation(0.9, 8.0, 0.25), 1e-12);
}

// Errors e = sqrt(c) a + sqrt(1 - c) w (a: unit AR(1) with time constant tau, w white) on a
// stream of 400 sightings 0.25 s apart; each stream's weighted mean (weights 1 / factor) over
// 2000 streams. The claimed variance 1 / sum(1 / factor) must match the mean's variance: about
// 10% below it (the stream's first sighting, counted in full, holds 7% of the weight), with a
// sampling error of 3.2% (the variance of 2000 draws); 1 / N, as if independent, is about 30
// times too small.
TEST(SightingCorrelation, InflatedWeightsClaimTheVarianceTheStreamsMeanReallyHas) {
  constexpr double kFraction = 0.8, kTau = 5.0, kDt = 0.25;
  constexpr int kN = 400, kStreams = 2000;
  const SightingCorrelation c{kFraction, kTau, 0.0, 1.0};
  const double phi = std::exp(-kDt / kTau);
  Rng rng = MakeStream(17, 0, Purpose::kWorld);
  double sum_sq = 0.0, claimed = 0.0;
  for (int s = 0; s < kStreams; ++s) {
    SightingMemory memory;
    double a = rng.Normal(), num = 0.0, den = 0.0;
    for (int k = 0; k < kN; ++k) {
      if (k > 0) a = phi * a + std::sqrt(1.0 - phi * phi) * rng.Normal();
      const double e = std::sqrt(kFraction) * a + std::sqrt(1.0 - kFraction) * rng.Normal();
      const double w = 1.0 / memory.Next(c, 3, k * kDt).range;
      num += w * e;
      den += w;
    }
    const double mean = num / den;
    sum_sq += mean * mean;
    claimed = 1.0 / den;  // the same for every stream
  }
  const double actual = sum_sq / kStreams;
  std::printf("  weighted mean's variance %.4f, claimed %.4f, as if independent %.4f\n", actual,
              claimed, 1.0 / kN);
  EXPECT_GT(actual / claimed, 0.9) << "actual " << actual << " claimed " << claimed;
  EXPECT_LT(actual / claimed, 1.3) << "actual " << actual << " claimed " << claimed;
  EXPECT_GT(actual / (1.0 / kN), 15.0);  // independence would be badly overconfident
}

}  // namespace
}  // namespace mcb
