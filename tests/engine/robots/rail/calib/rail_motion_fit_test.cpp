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

// A run whose speed error is relative (gain * u (1 + g), g Gauss-Markov, tau 3 s, sigma 0.05)
// plus white position noise of 2e-4 m^2 per metre driven, at speeds 0.05 to 0.4 m/s and
// standing still: the speed-proportional fit finds both (rail_models.h), the absolute one has
// no per-metre term.
TEST(RailMotionFit, RecoversSpeedProportionalDrift) {
  RailLog log;
  log.name = "synthetic.csv";
  Rng rng = MakeStream(3, 0, Purpose::kData);
  const int n = 6000;
  const double speeds[] = {0.0, 0.05, -0.2, 0.4, -0.05, 0.2, -0.4};
  for (int k = 0; k < n; ++k) {
    log.time_s.push_back(0.06 * k);
    log.command_mps.push_back(speeds[(k / 60) % 7]);
  }
  const double a = std::exp(-0.06 / 3.0);
  double x = 1.5, g = 0.05 * rng.Normal();
  for (int k = 0; k < n; ++k) {
    log.range_m.push_back(x);
    const double s = 0.9 * log.command_mps[static_cast<std::size_t>(k)];
    x += 0.06 * s * (1 + g) + std::sqrt(2e-4 * std::abs(s) * 0.06) * rng.Normal();
    g = a * g + 0.05 * std::sqrt(1 - a * a) * rng.Normal();
  }
  RailMotionFitOptions o;
  o.drift = RailDrift::kProportional;
  auto m = FitRailMotion(log, o);
  ASSERT_TRUE(m.ok());
  EXPECT_NEAR(m->gain, 0.9, 0.02);  // it takes up the run's mean g (about 0.007 sd)
  EXPECT_EQ(m->gm_sigma_mps, 0.0);
  EXPECT_NEAR(m->gm_sigma_rel, 0.05, 0.02);
  EXPECT_NEAR(m->q_white_m2_per_m, 2e-4, 0.7e-4);
  EXPECT_LT(m->q_white_m2_per_s, 1e-6);
  o.drift = RailDrift::kAbsolute;
  auto abs = FitRailMotion(log, o);
  ASSERT_TRUE(abs.ok());
  EXPECT_EQ(abs->gm_sigma_rel, 0.0);
  EXPECT_EQ(abs->q_white_m2_per_m, 0.0);
  EXPECT_GT(abs->gm_sigma_mps, 0.0);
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
