// The rail EKF judged by the point consistency tests (stats/consistency.h) on a linear-Gaussian
// case drawn from the filter's own two-state model, where the verdict is known: the matched
// filter is consistent, R x 4 pessimistic, Q / 4 optimistic.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mcb/core/random.h"
#include "mcb/robots/rail/rail_ekf.h"
#include "mcb/stats/consistency.h"

namespace mcb {
namespace {

constexpr double kDt = 0.1, kSpeed = 0.2;
constexpr int kConsistencySteps = 200, kConsistencyTrials = 100;

struct RailCase {
  RailProcessNoise truth;   // the world's process noise
  double sigma_v = 0.02;    // the world's reading noise, m
  double r_scale = 1.0;     // the filter's R = r_scale sigma_v^2
  double q_scale = 1.0;     // the filter's q_w and sigma_e^2 = q_scale times the world's
};

RailProcessNoise WorldNoise() {
  RailProcessNoise q;
  q.velocity_state = true;
  q.q_m2_per_s = 1e-3;
  q.tau_s = 2.0;
  q.sigma_e_mps = 0.05;
  return q;
}

PointConsistency RunRail(const RailCase& c, std::uint64_t seed) {
  RailSensorModel m;  // h(x) = x, constant sigma, usable everywhere
  m.params = {0.0, 1.0};
  m.sigma0 = c.sigma_v * std::sqrt(c.r_scale);
  m.sigma1 = 0.0;
  m.sigma_min = 1e-9;
  m.usable_lo_m = -100;
  m.usable_hi_m = 100;
  RailProcessNoise filter = c.truth;
  filter.q_m2_per_s *= c.q_scale;
  filter.sigma_e_mps *= std::sqrt(c.q_scale);
  const double a = std::exp(-kDt / c.truth.tau_s);
  std::vector<TrialOutcome> outcomes;
  StepNeesSums sums;
  for (int t = 0; t < kConsistencyTrials; ++t) {
    Rng world = MakeStream(seed, static_cast<std::uint64_t>(t), Purpose::kWorld);
    RailBelief b;
    b.x_m = 1.0;
    b.P_m2 = 0.01;
    b.P11 = filter.sigma_e_mps * filter.sigma_e_mps;
    // The truth starts from the filter's prior (with the world's stationary speed error).
    double x = b.x_m + world.Normal(0.0, std::sqrt(b.P_m2));
    double e = world.Normal(0.0, c.truth.sigma_e_mps);
    TrialMetricsBuilder builder(LostRule{1e9, 1, 1e9});
    for (int k = 0; k < kConsistencySteps; ++k) {
      if (k > 0) {
        x += (kSpeed + e) * kDt + world.Normal(0.0, std::sqrt(c.truth.q_m2_per_s * kDt));
        e = a * e + world.Normal(0.0, c.truth.sigma_e_mps * std::sqrt(1.0 - a * a));
        RailPredict(&b, kSpeed, kDt, filter);
      }
      StepRecord r;
      r.step = static_cast<std::uint64_t>(k);
      double nis = 0.0;
      if (RailUpdate(&b, m, x + world.Normal(0.0, c.sigma_v), 0.0, 1e9, &nis) == UpdateResult::kAccepted) {
        r.nis = nis;
        r.nis_dof = 1;
      }
      r.has_truth = true;
      r.position_error_m = std::fabs(b.x_m - x);
      r.nees = (b.x_m - x) * (b.x_m - x) / b.P_m2;  // position only, as rail_trial.cpp
      r.nees_dof = 1;
      builder.Add(r);
    }
    outcomes.push_back(builder.Finish());
    sums.Add(outcomes.back());
  }
  return TestPoint(outcomes, sums);
}

TEST(RailEkfConsistency, MatchedFilterIsJudgedConsistent) {
  RailCase c;
  c.truth = WorldNoise();
  const PointConsistency p = RunRail(c, 3);
  EXPECT_EQ(p.nees.verdict, Verdict::kConsistent) << "ANEES " << p.nees.mean_per_dof;
  EXPECT_EQ(p.nis.verdict, Verdict::kConsistent) << "ANIS " << p.nis.mean_per_dof;
  EXPECT_TRUE(p.whiteness.white) << "autocorr " << p.whiteness.autocorr << " bound " << p.whiteness.bound95;
  EXPECT_GE(p.steps.fraction, 0.90);
}

TEST(RailEkfConsistency, MeasurementNoiseTimesFourIsJudgedPessimistic) {
  RailCase c;
  c.truth = WorldNoise();
  c.r_scale = 4.0;
  const PointConsistency p = RunRail(c, 3);
  EXPECT_EQ(p.nees.verdict, Verdict::kPessimistic) << "ANEES " << p.nees.mean_per_dof;
  EXPECT_EQ(p.nis.verdict, Verdict::kPessimistic) << "ANIS " << p.nis.mean_per_dof;
  EXPECT_LT(p.steps.fraction, 0.5);
}

TEST(RailEkfConsistency, ProcessNoiseOverFourIsJudgedOptimistic) {
  RailCase c;
  c.truth = WorldNoise();
  c.q_scale = 0.25;
  const PointConsistency p = RunRail(c, 3);
  EXPECT_EQ(p.nees.verdict, Verdict::kOptimistic) << "ANEES " << p.nees.mean_per_dof;
  EXPECT_EQ(p.nis.verdict, Verdict::kOptimistic) << "ANIS " << p.nis.mean_per_dof;
  EXPECT_FALSE(p.whiteness.white) << "autocorr " << p.whiteness.autocorr;
  EXPECT_LT(p.steps.fraction, 0.5);
}

}  // namespace
}  // namespace mcb
