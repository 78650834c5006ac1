// The rail EKF's sensor error states (robots/rail/rail_error_states.h): without error states
// they are the two-state filter; on a linear sensor whose error shares a Gauss-Markov part over
// position (the case where the verdict is known) the filter with the state is consistent and the
// one that treats the readings as independent is optimistic.
#include "mcb/robots/rail/rail_error_states.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mcb/core/random.h"
#include "mcb/stats/chi_square.h"

namespace mcb {
namespace {

RailSensorModel CorrelatedLinearSensor(double corr_fraction, double corr_length_m) {
  RailSensorModel m;
  m.curve = RailCurve::kPolynomial;
  m.params = {0.05, 1.0};  // h(x) = 0.05 + x
  m.sigma0 = 0.01;
  m.sigma1 = 0.0;
  m.sigma_min = 1e-4;
  m.usable_lo_m = 0.0;
  m.usable_hi_m = 10.0;
  m.corr_fraction = corr_fraction;
  m.corr_length_m = corr_length_m;
  return m;
}

TEST(RailErrorStates, WithoutErrorStatesTheyAreTheTwoStateFilter) {
  RailProcessNoise q;
  q.velocity_state = true;
  q.q_m2_per_s = 1e-5;
  q.q_m2_per_m = 2e-5;
  q.tau_s = 3.0;
  q.sigma_e_mps = 0.02;
  RailBelief two;
  two.x_m = 1.0;
  two.P_m2 = 1e-3;
  two.P11 = 4e-4;
  RailErrorStateBelief aug = AugmentRailBelief(two, nullptr, 0);
  const RailSensorModel m = CorrelatedLinearSensor(0.0, 0.0);
  const RailReadingSpan span = m.PlausibleSpan();
  for (int k = 0; k < 50; ++k) {
    const double a = std::exp(-0.05 / q.tau_s);
    RailPredictDecayed(&two, 0.2, 0.05, a, q);
    RailPredictErrorStates(&aug, 0.2, 0.05, a, q, nullptr, nullptr);
    const double z = 0.05 + 1.0 + 0.011 * k + 0.003 * std::sin(k);
    double nis_two = 0.0, nis_aug = 0.0;
    ASSERT_EQ(RailUpdate(&two, m, span, z, 0.0, 6.63, &nis_two, 1.0),
              RailUpdateErrorState(&aug, m, span, z, 0.0, 6.63, -1, 0.0, &nis_aug));
    const RailBelief back = RailBeliefOf(aug);
    ASSERT_NEAR(back.x_m, two.x_m, 1e-12) << "step " << k;
    ASSERT_NEAR(back.e_mps, two.e_mps, 1e-12) << "step " << k;
    ASSERT_NEAR(back.P_m2, two.P_m2, 1e-12 * two.P_m2) << "step " << k;
    ASSERT_NEAR(back.P01, two.P01, 1e-12 * std::abs(two.P11)) << "step " << k;
    ASSERT_NEAR(back.P11, two.P11, 1e-12 * two.P11) << "step " << k;
    ASSERT_NEAR(nis_aug, nis_two, 1e-9) << "step " << k;
  }
}

// A world of one linear sensor moving 1 mm per step, its standardised error b + w with b a
// Gauss-Markov process in position (c 0.5, L 5 cm: about 50 readings share it), and a truth with
// the filter's own random walk. Per trial the final step's NEES; over M trials M ANEES is
// chi-square(M) for a consistent filter (Bar-Shalom, Li and Kirubarajan (2001), 5.4.2).
struct Verdicts {
  double anees_state = 0.0, anees_independent = 0.0;
};

Verdicts RunLinearWorld(int trials) {
  constexpr double kWorldC = 0.5, kWorldL = 0.05, kWorldSpeed = 0.1, kWorldDt = 0.01, kWorldQ = 1e-6;
  constexpr int kWorldSteps = 400;
  const RailSensorModel m = CorrelatedLinearSensor(kWorldC, kWorldL);
  const RailReadingSpan span = m.PlausibleSpan();
  RailProcessNoise q;
  q.q_m2_per_s = kWorldQ;  // position only: x <- x + s dt, P <- P + q dt
  Verdicts v;
  for (int t = 0; t < trials; ++t) {
    Rng g = MakeStream(11, static_cast<std::uint64_t>(t), Purpose::kWorld);
    double x = 1.0, b = std::sqrt(kWorldC) * g.Normal();
    RailBelief independent;
    independent.x_m = x + 0.01 * g.Normal();
    independent.P_m2 = 1e-4;
    const double c = kWorldC;
    RailErrorStateBelief state = AugmentRailBelief(independent, &c, 1);
    for (int k = 0; k < kWorldSteps; ++k) {
      if (k > 0) {
        x += kWorldSpeed * kWorldDt + std::sqrt(kWorldQ * kWorldDt) * g.Normal();
        const double r = std::exp(-std::abs(kWorldSpeed * kWorldDt) / kWorldL);
        b = r * b + std::sqrt(kWorldC * (1 - r * r)) * g.Normal();
        RailPredictDecayed(&independent, kWorldSpeed, kWorldDt, 1.0, q);
        RailPredictErrorStates(&state, kWorldSpeed, kWorldDt, 1.0, q, &r, &c);
      }
      const double z = m.Predict(x) + m.sigma0 * (b + std::sqrt(1 - kWorldC) * g.Normal());
      double nis = 0.0;
      RailUpdate(&independent, m, span, z, 0.0, 1e9, &nis, 1.0);
      RailUpdateErrorState(&state, m, span, z, 0.0, 1e9, 0, c, &nis);
    }
    const double e_i = independent.x_m - x, e_s = state.mean[0] - x;
    v.anees_independent += e_i * e_i / independent.P_m2 / trials;
    v.anees_state += e_s * e_s / state.P[0][0] / trials;
  }
  return v;
}

TEST(RailErrorStates, SharedErrorAsAStateIsConsistentAndIndependentReadingsAreOptimistic) {
  constexpr int kLinearTrials = 300;
  const Verdicts v = RunLinearWorld(kLinearTrials);
  // Two-sided 99.9% acceptance interval of ANEES for M = 300, n = 1.
  const double lo = ChiSquareQuantile(0.0005, kLinearTrials) / kLinearTrials;
  const double hi = ChiSquareQuantile(0.9995, kLinearTrials) / kLinearTrials;
  std::printf("ANEES with the state %.3f, independent %.3f; interval [%.3f, %.3f]\n",
              v.anees_state, v.anees_independent, lo, hi);
  EXPECT_GE(v.anees_state, lo);
  EXPECT_LE(v.anees_state, hi);
  EXPECT_GT(v.anees_independent, hi);  // optimistic: it averaged the shared error as noise
}

}  // namespace
}  // namespace mcb
