// Delay detection on synthetic readings of a moving robot.
#include "mcb/robots/rail/calib/delay.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mcb/core/random.h"

namespace mcb {
namespace {

// z = x + N(0, 4 mm), usable over [0, 5] m.
RailSensorModel LinearSensor() {
  RailSensorModel m;
  m.params = {0.0, 1.0};
  m.sigma0 = 0.004;
  m.usable_lo_m = 0.0;
  m.usable_hi_m = 5.0;
  return m;
}

TEST(DelayEstimate, RecoversAKnownDelayDespiteOutliers) {
  const RailSensorModel m = LinearSensor();
  Rng rng = MakeStream(7, 0, Purpose::kData);
  std::vector<double> t, x, z;
  for (int k = 0; k < 3000; ++k) {
    t.push_back(0.06 * k);
    x.push_back(1.5 + 1.2 * std::sin(0.2 * t.back()));
  }
  for (int k = 0; k < 3000; ++k) {
    const double xd = InterpolateAt(t, x, t[k] - 0.42);
    z.push_back(rng.Uniform() < 0.2 ? rng.Uniform(0, 8) : xd + 0.004 * rng.Normal());
  }
  const DelayEstimate d = EstimateDelay(m, t, x, z);
  EXPECT_NEAR(d.delay_s, 0.42, 0.02);
  EXPECT_LT(d.misfit, d.misfit_at_zero);
}

TEST(DelayEstimate, KeepsNoDelayThatASlowRobotCannotShow) {
  // At 5 mm/s a 0.3 s delay is 1.5 mm, under the sensor's 4 mm noise: whatever delay fits best,
  // the one kept is one that fits the truth (none) as well.
  const RailSensorModel m = LinearSensor();
  int small = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    Rng rng = MakeStream(seed, 0, Purpose::kData);
    std::vector<double> t, x, z;
    for (int k = 0; k < 3000; ++k) {
      t.push_back(0.06 * k);
      x.push_back(1.0 + 0.005 * t.back());
      z.push_back(rng.Uniform() < 0.2 ? rng.Uniform(0, 8) : x.back() + 0.004 * rng.Normal());
    }
    const DelayEstimate d = EstimateDelay(m, t, x, z);
    EXPECT_LE(d.delay_s, d.best_fit_delay_s);
    small += d.delay_s <= 0.05;
  }
  EXPECT_GE(small, 9);
}

}  // namespace
}  // namespace mcb
