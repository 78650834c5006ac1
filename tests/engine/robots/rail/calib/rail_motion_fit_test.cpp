// The rail motion fit on synthetic runs with a known gain and lag: a fast run shows its lag, a
// slow run cannot, and then the fit keeps the smallest lag that fits as well.
#include "mcb/robots/rail/calib/rail_motion_fit.h"

#include <gtest/gtest.h>

#include <cmath>

#include "mcb/robots/rail/calib/delay.h"
#include "mcb/core/random.h"

namespace mcb {

namespace {

// A run at 60 ms steps whose speed is gain * u(t - lag) plus a slowly varying speed error and
// truth noise; u alternates between +speed and -speed every `period_s`.
RailLog SyntheticRun(double speed_mps, double period_s, double gain, double lag_s,
                     std::uint64_t seed) {
  RailLog log;
  log.name = "synthetic.csv";
  Rng rng = MakeStream(seed, 0, Purpose::kData);
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const double t = 0.06 * k;
    log.time_s.push_back(t);
    const double phase = std::fmod(t, 2 * period_s);
    log.command_mps.push_back(t < 1.0 ? 0.0 : phase < period_s ? speed_mps : -speed_mps);
  }
  double x = 1.0, e = 0.0;
  for (int k = 0; k < n; ++k) {
    log.range_m.push_back(x + 0.0013 * rng.Normal());
    if (k + 1 == n) break;
    const double t = log.time_s[static_cast<std::size_t>(k)];
    const double u = InterpolateAt(log.time_s, log.command_mps, t - lag_s);
    const double commanded = t - lag_s < 0 ? 0.0 : u;
    e = 0.98 * e + 0.2 * 0.01 * rng.Normal();
    x += 0.06 * (gain * commanded + e);
  }
  return log;
}

TEST(RailMotionFit, RecoversGainAndLagOfAFastRun) {
  const RailLog log = SyntheticRun(0.4, 4.0, 0.88, 0.3, 1);
  auto m = FitRailMotion(log, {});
  ASSERT_TRUE(m.ok());
  EXPECT_NEAR(m->gain, 0.88, 0.01);
  // Lags within one sample interval (60 ms) of each other give the same modelled speeds.
  EXPECT_NEAR(m->lag_s, 0.3, 0.06) << "least squares at " << m->best_fit_lag_s;
}

TEST(RailMotionFit, KeepsNoLagThatASlowRunCannotShow) {
  // At 0.02 m/s with a change every 60 s, a lag of 0.3 s moves the robot by 6 mm once a minute:
  // the drift hides it. Whatever lag fits best, the one kept must fit the truth (0) as well.
  int small = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    auto m = FitRailMotion(SyntheticRun(0.02, 60.0, 0.9, 0.0, 10 + seed), {});
    ASSERT_TRUE(m.ok());
    EXPECT_LE(m->lag_s, m->best_fit_lag_s);
    small += m->lag_s <= 0.05;
  }
  EXPECT_GE(small, 9);
}

TEST(RailMotionFit, NeedsTruth) {
  RailLog log = SyntheticRun(0.1, 4.0, 1.0, 0.0, 2);
  log.range_m.clear();
  auto m = FitRailMotion(log, {});
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().message.find("range"), std::string::npos);
}

}  // namespace
}  // namespace mcb
