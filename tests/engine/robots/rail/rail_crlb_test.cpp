// The simulated rail world's posterior Cramer-Rao bound (robots/rail/rail_crlb.h): a world of
// linear sensors without delay or outliers is linear-Gaussian, where the bound is the Kalman
// filter's covariance (checked against the textbook equations); trials of rail-sim carry the
// bound whatever sensors the estimator reads, and recorded runs carry none.
#include "mcb/robots/rail/rail_crlb.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <vector>

#include "mcb/robots/rail/calib/delay.h"
#include "mcb/stats/trial_metrics.h"
#include "robots/rail/rail_point.h"
#include "runner/point_builder.h"
#include "support/build_context.h"

namespace mcb {
namespace {

TEST(RailCrlb, LinearSensorsGiveTheKalmanCovarianceOfTheWorldsModel) {
  RailModels models;
  models.motion.gm_tau_s = 2.0;
  models.motion.gm_sigma_mps = 0.05;
  models.motion.q_white_m2_per_s = 1e-4;
  for (int s = 0; s < kRailSensorCount; ++s) {
    RailSensorModel& m = models.sensors[static_cast<std::size_t>(s)];
    m.curve = RailCurve::kPolynomial;
    m.params = {0.1, 1.0 + 0.5 * s};  // h(x) = 0.1 + (1 + s/2) x: slope 1 + s/2
    m.sigma0 = 0.02 * (s + 1);
    m.sigma1 = 0.0;
    m.outlier_rate = s == 5 ? 1.0 : 0.0;  // sensor 5 reads only outliers: no information
  }
  std::vector<double> t, x;
  for (int k = 0; k < 100; ++k) {
    t.push_back(0.1 * k);
    x.push_back(1.0 + 0.01 * k);
  }
  const double sigma0 = 0.2;
  const std::vector<StepBound> b = RailSimulatorBound(t, x, models, sigma0);
  ASSERT_EQ(b.size(), t.size());
  // The Kalman filter of the same linear model, readings processed one at a time.
  Eigen::Matrix2d P = Eigen::Vector2d(sigma0 * sigma0, 0.05 * 0.05).asDiagonal();
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (k > 0) {
      const double a = std::exp(-0.1 / 2.0);
      Eigen::Matrix2d F;
      F << 1.0, 0.1, 0.0, a;
      P = F * P * F.transpose() + Eigen::Matrix2d(Eigen::Vector2d(1e-5, 0.0025 * (1 - a * a)).asDiagonal());
    }
    for (int s = 0; s < 5; ++s) {
      const Eigen::RowVector2d H(1.0 + 0.5 * s, 0.0);
      const double R = std::pow(0.02 * (s + 1), 2);
      const Eigen::Vector2d K = P * H.transpose() / ((H * P * H.transpose())(0, 0) + R);
      P = (Eigen::Matrix2d::Identity() - K * H) * P;
    }
    EXPECT_NEAR(b[k].position_sigma_m, std::sqrt(P(0, 0)), 1e-12) << "step " << k;
    EXPECT_TRUE(std::isnan(b[k].heading_sigma_rad));
  }
}

// A Gauss-Markov speed and six sensors of both curve kinds (polynomial, inverse), with
// different noises, an outlier rate and delays (some zero): the bound tests' common models.
RailModels SixMixedSensors() {
  RailModels models;
  models.motion.gm_tau_s = 1.5;
  models.motion.gm_sigma_mps = 0.04;
  models.motion.q_white_m2_per_s = 2e-4;
  for (int s = 0; s < kRailSensorCount; ++s) {
    RailSensorModel& m = models.sensors[static_cast<std::size_t>(s)];
    m.curve = s < 2 ? RailCurve::kPolynomial : RailCurve::kInverse;
    m.params = s < 2 ? std::vector<double>{0.05, 1.0, 0.02 * s} : std::vector<double>{0.3, 0.1, 0.2, 0.01};
    m.sigma0 = 0.01 * (s + 1);
    m.sigma1 = 0.002;
    m.outlier_rate = 0.1;
    m.delay_s = s % 3 == 0 ? 0.0 : 0.03 * s;
  }
  return models;
}

TEST(RailCrlb, GivenDecaysAndDelayedTruthGiveTheSameBits) {
  // The trial runner hands the bound its precomputed decays exp(-dt / tau) and each sensor's
  // delayed truth (InterpolateAt at t - delay); the bound computed from those must be the one it
  // computes itself, bit for bit: uneven steps, delayed and undelayed sensors, curved (inverse)
  // and linear curves, a rest interval.
  const RailModels models = SixMixedSensors();
  std::vector<double> t, x, speed;
  double time = 0.0;
  for (int k = 0; k < 700; ++k) {  // more than two of the bound's 256-step blocks
    t.push_back(time);
    x.push_back(0.2 + 1.5 * std::sin(0.01 * k) * std::sin(0.01 * k));
    speed.push_back(k >= 300 && k < 320 ? 0.0 : 0.1);
    time += 0.05 + 0.001 * std::sin(0.7 * k);  // uneven in the last bits and beyond
  }
  std::vector<double> decay(t.size() - 1);
  for (std::size_t k = 0; k + 1 < t.size(); ++k) decay[k] = std::exp(-(t[k + 1] - t[k]) / 1.5);
  std::array<std::vector<double>, kRailSensorCount> delayed;
  std::array<const double*, kRailSensorCount> ptr{};
  for (std::size_t s = 0; s < kRailSensorCount; ++s) {
    for (double tk : t) delayed[s].push_back(InterpolateAt(t, x, tk - models.sensors[s].delay_s));
    ptr[s] = delayed[s].data();
  }
  const std::vector<StepBound> own = RailSimulatorBound(t, x, models, 0.3, speed);
  const std::vector<StepBound> given = RailSimulatorBound(t, x, models, 0.3, speed, &decay, &ptr);
  ASSERT_EQ(own.size(), given.size());
  int differing = 0;
  for (std::size_t k = 0; k < own.size(); ++k)
    differing += own[k].position_sigma_m == given[k].position_sigma_m ? 0 : 1;
  EXPECT_EQ(differing, 0);
  EXPECT_LT(own.front().position_sigma_m, 0.3 / 10);  // the readings inform (prior sigma 0.3)
}

// With no sensor correlated the correlated world's bound is the plain one (to rounding: other
// arithmetic); with correlated sensors it is wider on average (a reading repeats part of the last
// one's error, so it adds less about the position). Not at every step: the shared part cancels in
// the difference of two readings, which then measures the displacement (and the speed error)
// better, and the bound of a moving robot may dip below the plain one for a while.
TEST(RailCrlb, CorrelatedWorldBoundReducesToThePlainOneAndIsWiderWithCorrelation) {
  RailModels models = SixMixedSensors();
  models.motion.q_white_m2_per_m = 1e-4;
  std::vector<double> t, x, speed;
  for (int k = 0; k < 500; ++k) {
    t.push_back(0.05 * k);
    x.push_back(0.2 + 1.5 * std::sin(0.01 * k) * std::sin(0.01 * k));
    speed.push_back(k >= 300 && k < 320 ? 0.0 : 0.1);
  }
  std::vector<double> decay(t.size() - 1, std::exp(-0.05 / 1.5));
  std::array<std::vector<double>, kRailSensorCount> delayed;
  std::array<const double*, kRailSensorCount> ptr{};
  for (std::size_t s = 0; s < kRailSensorCount; ++s) {
    for (double tk : t) delayed[s].push_back(InterpolateAt(t, x, tk - models.sensors[s].delay_s));
    ptr[s] = delayed[s].data();
  }
  const std::vector<StepBound> plain = RailSimulatorBound(t, x, models, 0.3, speed, &decay, &ptr);
  const std::vector<StepBound> none = RailCorrelatedWorldBound(t, x, models, 0.3, speed, decay, ptr);
  ASSERT_EQ(plain.size(), none.size());
  for (std::size_t k = 0; k < plain.size(); ++k)
    ASSERT_NEAR(none[k].position_sigma_m, plain[k].position_sigma_m, 1e-12 * plain[k].position_sigma_m)
        << "step " << k;
  models.sensors[0].corr_fraction = 0.5;
  models.sensors[0].corr_length_m = 0.05;
  models.sensors[3].corr_fraction = 0.3;
  models.sensors[3].corr_length_m = 0.2;
  const std::vector<StepBound> corr = RailCorrelatedWorldBound(t, x, models, 0.3, speed, decay, ptr);
  double sum_plain = 0.0, sum_corr = 0.0;
  for (std::size_t k = 0; k < plain.size(); ++k) {
    sum_plain += plain[k].position_sigma_m;
    sum_corr += corr[k].position_sigma_m;
  }
  std::printf("mean bound: plain %.5f m, correlated %.5f m\n", sum_plain / plain.size(),
              sum_corr / corr.size());
  EXPECT_GT(sum_corr, 1.05 * sum_plain);
}

// The correlated world's bound (written out over padded rows, with baseline and AVX2 variants)
// against the textbook recursion on dense matrices, P <- F P F' + Q, then per reading
// P <- P - P H' H P / (H P H' + 1/w), for two and four correlated sensors (states of 4 and 6, the
// sizes whose rows are padded differently) along an uneven, partly resting trajectory.
TEST(RailCrlb, CorrelatedWorldBoundIsTheDenseKalmanRecursion) {
  RailModels models = SixMixedSensors();
  models.motion.q_white_m2_per_m = 1e-4;
  std::vector<double> t, x, speed;
  for (int k = 0; k < 400; ++k) {
    t.push_back(0.05 * k + 0.001 * (k % 7));
    x.push_back(0.2 + 1.5 * std::sin(0.012 * k) * std::sin(0.012 * k));
    speed.push_back(k >= 250 && k < 270 ? 0.0 : 0.1 + 0.05 * std::sin(0.03 * k));
  }
  std::vector<double> decay;
  for (std::size_t k = 0; k + 1 < t.size(); ++k) decay.push_back(std::exp(-(t[k + 1] - t[k]) / 1.5));
  std::array<std::vector<double>, kRailSensorCount> delayed;
  std::array<const double*, kRailSensorCount> ptr{};
  for (std::size_t s = 0; s < kRailSensorCount; ++s) {
    for (double tk : t) delayed[s].push_back(InterpolateAt(t, x, tk - models.sensors[s].delay_s));
    ptr[s] = delayed[s].data();
  }
  for (const std::vector<int>& correlated : {std::vector<int>{1, 4}, std::vector<int>{0, 2, 3, 5}}) {
    SCOPED_TRACE(correlated.size());
    RailModels mm = models;
    std::vector<int> state_of(kRailSensorCount, -1);
    for (std::size_t j = 0; j < correlated.size(); ++j) {
      RailSensorModel& s = mm.sensors[static_cast<std::size_t>(correlated[j])];
      s.corr_fraction = 0.2 + 0.1 * static_cast<double>(j);
      s.corr_length_m = 0.05 + 0.05 * static_cast<double>(j);
      state_of[static_cast<std::size_t>(correlated[j])] = static_cast<int>(j);
    }
    const std::vector<StepBound> fast = RailCorrelatedWorldBound(t, x, mm, 0.3, speed, decay, ptr);
    const int n = 2 + static_cast<int>(correlated.size());
    const double sigma_e = DriftSigma(mm.motion);
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
    P(0, 0) = 0.3 * 0.3;
    P(1, 1) = sigma_e * sigma_e;
    for (std::size_t j = 0; j < correlated.size(); ++j)
      P(2 + static_cast<int>(j), 2 + static_cast<int>(j)) = mm.sensors[static_cast<std::size_t>(correlated[j])].corr_fraction;
    ASSERT_EQ(fast.size(), t.size());
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (k > 0 && speed[k - 1] == 0.0) {  // at rest: held
        EXPECT_NEAR(fast[k].position_sigma_m, std::sqrt(P(0, 0)), 1e-10 * std::sqrt(P(0, 0)));
        continue;
      }
      if (k > 0) {
        const double dt = t[k] - t[k - 1], a = decay[k - 1], s = speed[k - 1];
        Eigen::MatrixXd F = Eigen::MatrixXd::Identity(n, n), Q = Eigen::MatrixXd::Zero(n, n);
        F(0, 1) = DriftScale(mm.motion, s) * dt;
        F(1, 1) = a;
        Q(0, 0) = (mm.motion.q_white_m2_per_s + mm.motion.q_white_m2_per_m * std::abs(s)) * dt;
        Q(1, 1) = sigma_e * sigma_e * (1 - a * a);
        for (std::size_t j = 0; j < correlated.size(); ++j) {
          const RailSensorModel& sm = mm.sensors[static_cast<std::size_t>(correlated[j])];
          const double* xd = ptr[static_cast<std::size_t>(correlated[j])];
          const double r = std::exp(-std::abs(xd[k] - xd[k - 1]) / sm.corr_length_m);
          const int jj = 2 + static_cast<int>(j);
          F(jj, jj) = r;
          Q(jj, jj) = sm.corr_fraction * (1 - r * r);
        }
        P = F * P * F.transpose() + Q;
      }
      const double cs = DriftScale(mm.motion, speed[k]);
      for (std::size_t i = 0; i < kRailSensorCount; ++i) {
        const RailSensorModel& sm = mm.sensors[i];
        const double xi = ptr[i][k], sl = sm.JacobianX(xi), sig = sm.Sigma(xi);
        const int j = state_of[i];
        const double w = (1 - sm.outlier_rate) / (sig * sig * (j >= 0 ? 1 - sm.corr_fraction : 1.0));
        Eigen::RowVectorXd H = Eigen::RowVectorXd::Zero(n);
        H(0) = sl;
        H(1) = -sm.delay_s * cs * sl;
        if (j >= 0) H(2 + j) = sig;
        const Eigen::VectorXd PHt = P * H.transpose();
        P -= PHt * PHt.transpose() / ((H * PHt)(0) + 1 / w);
      }
      ASSERT_NEAR(fast[k].position_sigma_m, std::sqrt(P(0, 0)), 1e-10 * std::sqrt(P(0, 0))) << "step " << k;
    }
  }
}

// In the world of independent sensor errors (correlated_errors false) with the filter for it, so
// that one trial shows the efficiency order (in the correlated world the two are within noise).
TrialOutcome RunRail(const char* type, const nlohmann::json& sensors, std::vector<double>* bound) {
  nlohmann::json scenario = {
      {"robot", "rail"},
      {"source", {{"type", type}, {std::string(type) == "recorded" ? "run" : "profile", "enmt482/rail/training1.csv"}}}};
  if (std::string(type) == "simulated") scenario["source"]["correlated_errors"] = false;
  auto runner = BuildRailPoint(scenario, {{"type", "ekf"}, {"sensors", sensors}, {"sensor_error_state", false}}, testing::TestBuildContext());
  EXPECT_TRUE(runner.ok()) << (runner.ok() ? "" : Describe(runner.error()));
  if (!runner.ok()) return ErrorOutcome("not built");
  struct Sink : StepSink {
    std::vector<double>* out;
    void OnStep(const StepRecord& r) override { out->push_back(r.bound_position_sigma_m); }
  } sink;
  sink.out = bound;
  TrialOutcome o = (*runner)->Run(TrialContext{5, 0}, &sink);
  EXPECT_FALSE(o.error) << o.error_message;
  return o;
}

TEST(RailCrlb, SimulatedTrialsCarryTheBoundWhateverTheEstimatorReads) {
  std::vector<double> three, one;
  const TrialOutcome a = RunRail("simulated", {"sonar1", "ir3", "ir4"}, &three);
  const TrialOutcome b = RunRail("simulated", {"sonar1"}, &one);
  ASSERT_GT(three.size(), 1000u);
  EXPECT_EQ(three, one);
  for (double s : three) ASSERT_TRUE(std::isfinite(s) && s > 0.0);
  EXPECT_EQ(a.Get(Metric::kCrlbPositionRmse), b.Get(Metric::kCrlbPositionRmse));
  // One sensor leaves more of the world's information unused than three.
  EXPECT_GT(b.Get(Metric::kEfficiency), a.Get(Metric::kEfficiency));
  EXPECT_GT(a.Get(Metric::kEfficiency), 0.9);  // a bound: no estimator beats it beyond noise
}

TEST(RailCrlb, RecordedRunsHaveNoBound) {
  std::vector<double> bound;
  const TrialOutcome o = RunRail("recorded", {"sonar1", "ir3", "ir4"}, &bound);
  EXPECT_TRUE(std::isfinite(o.Get(Metric::kPositionRmse)));
  EXPECT_TRUE(std::isnan(o.Get(Metric::kCrlbPositionRmse)));
  EXPECT_TRUE(std::isnan(o.Get(Metric::kEfficiency)));
  for (double s : bound) ASSERT_TRUE(std::isnan(s));
}

}  // namespace
}  // namespace mcb
