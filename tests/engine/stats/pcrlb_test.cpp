// The PCRLB recursion (stats/pcrlb.h): on a linear-Gaussian model the bound is the Kalman
// filter's covariance exactly, Eq. (21) in information form agrees with the covariance form, and
// a Kalman filter run over simulated worlds attains it (efficiency 1 within its Monte Carlo
// interval, through the per-trial metrics of stats/trial_metrics.h).
#include "mcb/stats/pcrlb.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <vector>

#include "mcb/core/random.h"
#include "mcb/stats/step_record.h"
#include "mcb/stats/summary.h"
#include "mcb/stats/trial_metrics.h"

namespace mcb {
namespace {

// Constant-velocity target, position measured: x = [p, v], dt = 0.1 s.
struct LinearModel {
  Eigen::Matrix2d F = (Eigen::Matrix2d() << 1.0, 0.1, 0.0, 1.0).finished();
  Eigen::Matrix2d Q = (Eigen::Matrix2d() << 1e-4, 5e-4, 5e-4, 1e-2).finished();  // PSD, correlated
  Eigen::Matrix<double, 1, 2> H = (Eigen::Matrix<double, 1, 2>() << 1.0, 0.0).finished();
  double R = 0.04;
  Eigen::Matrix2d P0 = Eigen::Vector2d(0.25, 1.0).asDiagonal();
};

// The textbook Kalman filter covariance (Thrun et al., Table 3.1), an independent reference.
Eigen::Matrix2d KalmanCovarianceStep(const LinearModel& m, const Eigen::Matrix2d& P) {
  const Eigen::Matrix2d Pp = m.F * P * m.F.transpose() + m.Q;
  const double S = (m.H * Pp * m.H.transpose())(0, 0) + m.R;
  const Eigen::Vector2d K = Pp * m.H.transpose() / S;
  return (Eigen::Matrix2d::Identity() - K * m.H) * Pp;
}

TEST(Pcrlb, LinearGaussianBoundEqualsTheKalmanCovarianceExactly) {
  const LinearModel m;
  Pcrlb<2> bound(m.P0);
  Eigen::Matrix2d P = m.P0;
  for (int k = 0; k < 200; ++k) {
    bound.Predict(m.F, m.Q);
    bound.AddInformation<1>(m.H, Eigen::Matrix<double, 1, 1>(1.0 / m.R));
    P = KalmanCovarianceStep(m, P);
    EXPECT_LT((bound.bound() - P).cwiseAbs().maxCoeff(), 1e-12 * P.cwiseAbs().maxCoeff()) << "step " << k;
  }
}

TEST(Pcrlb, InformationFormOfEquation21MatchesTheCovarianceForm) {
  const LinearModel m;
  Pcrlb<2> covariance_form(m.P0), information_form(m.P0);
  const Eigen::Matrix2d Qi = m.Q.inverse();
  const Eigen::Matrix2d D11 = m.F.transpose() * Qi * m.F;
  const Eigen::Matrix2d D12 = -m.F.transpose() * Qi;
  const Eigen::Matrix2d D22 = Qi + m.H.transpose() * m.H / m.R;
  for (int k = 0; k < 50; ++k) {
    covariance_form.Predict(m.F, m.Q);
    covariance_form.AddInformation<1>(m.H, Eigen::Matrix<double, 1, 1>(1.0 / m.R));
    information_form.StepInformation(D11, D12, D22);
    const Eigen::Matrix2d& a = covariance_form.bound();
    EXPECT_LT((information_form.bound() - a).cwiseAbs().maxCoeff(), 1e-9 * a.cwiseAbs().maxCoeff()) << "step " << k;
  }
}

TEST(Pcrlb, SingularProcessNoiseAndZeroInformationRowsAreHandled) {
  // A state component that never moves and is never seen keeps its prior variance; Q = 0.
  Pcrlb<2> bound(Eigen::Vector2d(1.0, 4.0).asDiagonal());
  for (int k = 0; k < 10; ++k) {
    bound.Predict(Eigen::Matrix2d::Identity(), Eigen::Matrix2d::Zero());
    bound.AddInformation<2>(Eigen::Matrix2d::Identity(), Eigen::Vector2d(1.0, 0.0));
  }
  EXPECT_NEAR(bound.bound()(0, 0), 1.0 / 11.0, 1e-15);  // prior info 1 + ten readings of info 1
  EXPECT_DOUBLE_EQ(bound.bound()(1, 1), 4.0);
  EXPECT_DOUBLE_EQ(bound.bound()(0, 1), 0.0);
}

TEST(Pcrlb, KalmanFilterEfficiencyIsOneWithinItsMonteCarloInterval) {
  // 300 simulated worlds of 100 steps; the Kalman filter's per-trial metrics with the bound in
  // each step record. E[rmse^2] / crlb^2 = 1 exactly for the optimal filter (its covariance is
  // the mean squared error of every step), so efficiency^2 averages to 1: the test checks that
  // the 95% CI of the mean contains 1 (a fixed seed; a 5% chance of failing for a correct
  // filter would be too high for a test, so the interval is widened to 99.9%, 3.3 stderr).
  const LinearModel m;
  constexpr int kTrials = 300, kSteps = 100;
  std::vector<double> eff2;
  const Eigen::Matrix2d LQ = m.Q.llt().matrixL();
  const Eigen::Matrix2d L0 = m.P0.llt().matrixL();
  for (int t = 0; t < kTrials; ++t) {
    Rng world = MakeStream(7, static_cast<std::uint64_t>(t), Purpose::kWorld);
    Eigen::Vector2d x = L0 * Eigen::Vector2d(world.Normal(), world.Normal());  // truth ~ prior N(0, P0)
    Eigen::Vector2d xh = Eigen::Vector2d::Zero();
    Eigen::Matrix2d P = m.P0;
    Pcrlb<2> bound(m.P0);
    TrialMetricsBuilder metrics(LostRule{1e9, 1, 0.0});
    for (int k = 0; k < kSteps; ++k) {
      x = m.F * x + LQ * Eigen::Vector2d(world.Normal(), world.Normal());
      const double z = (m.H * x)(0, 0) + std::sqrt(m.R) * world.Normal();
      const Eigen::Matrix2d Pp = m.F * P * m.F.transpose() + m.Q;
      const Eigen::Vector2d xp = m.F * xh;
      const double S = (m.H * Pp * m.H.transpose())(0, 0) + m.R;
      const Eigen::Vector2d K = Pp * m.H.transpose() / S;
      xh = xp + K * (z - (m.H * xp)(0, 0));
      P = (Eigen::Matrix2d::Identity() - K * m.H) * Pp;
      bound.Predict(m.F, m.Q);
      bound.AddInformation<1>(m.H, Eigen::Matrix<double, 1, 1>(1.0 / m.R));
      StepRecord r;
      r.step = static_cast<std::uint64_t>(k);
      r.has_truth = true;
      r.position_error_m = std::abs(xh[0] - x[0]);
      r.bound_position_sigma_m = std::sqrt(bound.bound()(0, 0));
      metrics.Add(r);
    }
    const TrialOutcome o = metrics.Finish();
    ASSERT_TRUE(std::isfinite(o.Get(Metric::kEfficiency)));
    eff2.push_back(o.Get(Metric::kEfficiency) * o.Get(Metric::kEfficiency));
  }
  const Summary s = Summarize(eff2);
  EXPECT_NEAR(s.mean, 1.0, 3.3 * s.stderr_) << "mean efficiency^2 " << s.mean << " +- " << s.stderr_;
  EXPECT_LT(s.stderr_, 0.02);  // the check has power: 300 trials pin the mean to a few percent
}

}  // namespace
}  // namespace mcb
