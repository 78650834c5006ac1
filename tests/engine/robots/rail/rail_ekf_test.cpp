// The rail EKF against a Kalman filter computed by hand on a linear-Gaussian case.
#include "mcb/robots/rail/rail_ekf.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mcb {
namespace {

// A linear sensor h(x) = c0 + c1 x with constant sigma, usable everywhere.
RailSensorModel LinearSensor(double c0, double c1, double sigma) {
  RailSensorModel m;
  m.curve = RailCurve::kPolynomial;
  m.params = {c0, c1};
  m.sigma0 = sigma;
  m.sigma1 = 0.0;
  m.sigma_min = 1e-9;
  m.usable_lo_m = -100;
  m.usable_hi_m = 100;
  return m;
}

TEST(RailEkf, OneStateEqualsHandComputedKalmanFilter) {
  const RailSensorModel m = LinearSensor(0.1, 2.0, 0.05);
  RailBelief b;
  b.x_m = 1.0;
  b.P_m2 = 0.04;
  RailProcessNoise q;
  q.q_m2_per_s = 0.01;
  double x = 1.0, P = 0.04;  // by hand
  const double zs[] = {2.3, 2.45, 2.2, 2.6};
  for (double z : zs) {
    RailPredict(&b, 0.5, 0.1, q);
    x += 0.5 * 0.1;
    P += 0.01 * 0.1;
    const double S = 2.0 * P * 2.0 + 0.05 * 0.05;
    const double K = P * 2.0 / S;
    const double v = z - (0.1 + 2.0 * x);
    x += K * v;
    P = (1 - K * 2.0) * P;
    double nis = 0.0;
    ASSERT_EQ(RailUpdate(&b, m, z, 0.0, 1e9, &nis), UpdateResult::kAccepted);
    EXPECT_NEAR(b.x_m, x, 1e-12);
    EXPECT_NEAR(b.P_m2, P, 1e-15);
    EXPECT_NEAR(nis, v * v / S, 1e-9);
  }
}

TEST(RailEkf, TwoStateEqualsHandComputedKalmanFilter) {
  const RailSensorModel m = LinearSensor(0.0, 1.0, 0.02);
  RailBelief b;
  b.x_m = 0.5;
  b.P_m2 = 0.01;
  b.P11 = 0.0004;
  RailProcessNoise q;
  q.velocity_state = true;
  q.q_m2_per_s = 1e-4;
  q.tau_s = 2.0;
  q.sigma_e_mps = 0.02;
  // By hand with 2x2 matrices: state [x, e].
  double X[2] = {0.5, 0.0}, P[2][2] = {{0.01, 0.0}, {0.0, 0.0004}};
  const double dt = 0.06, s = 0.2, a = std::exp(-dt / 2.0);
  const double zs[] = {0.52, 0.55, 0.531, 0.56, 0.58};
  for (double z : zs) {
    RailPredict(&b, s, dt, q);
    const double F[2][2] = {{1, dt}, {0, a}};
    X[0] = X[0] + (s + X[1]) * dt;
    X[1] = a * X[1];
    double FP[2][2], Pn[2][2];
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) FP[i][j] = F[i][0] * P[0][j] + F[i][1] * P[1][j];
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) Pn[i][j] = FP[i][0] * F[j][0] + FP[i][1] * F[j][1];
    Pn[0][0] += 1e-4 * dt;
    Pn[1][1] += 0.02 * 0.02 * (1 - a * a);
    const double S = Pn[0][0] + 0.02 * 0.02;
    const double K[2] = {Pn[0][0] / S, Pn[1][0] / S};
    const double v = z - X[0];
    X[0] += K[0] * v;
    X[1] += K[1] * v;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) P[i][j] = Pn[i][j] - K[i] * Pn[0][j];
    double nis = 0.0;
    ASSERT_EQ(RailUpdate(&b, m, z, 0.0, 1e9, &nis), UpdateResult::kAccepted);
    EXPECT_NEAR(b.x_m, X[0], 1e-12);
    EXPECT_NEAR(b.e_mps, X[1], 1e-12);
    EXPECT_NEAR(b.P_m2, P[0][0], 1e-15);
    EXPECT_NEAR(b.P01, P[0][1], 1e-15);
    EXPECT_NEAR(b.P11, P[1][1], 1e-15);
  }
}

TEST(RailEkf, GatesAnInnovationBeyondTheChiSquareBound) {
  const RailSensorModel m = LinearSensor(0.0, 1.0, 0.01);
  RailBelief b;
  b.x_m = 1.0;
  b.P_m2 = 0.0001;
  double nis = 0.0;
  // S = 1e-4 + 1e-4 = 2e-4; v = 0.04 -> v^2/S = 8 > 6.63.
  EXPECT_EQ(RailUpdate(&b, m, 1.04, 0.0, 6.6349, &nis), UpdateResult::kRejected);
  EXPECT_DOUBLE_EQ(b.x_m, 1.0);
  EXPECT_EQ(RailUpdate(&b, m, 1.03, 0.0, 6.6349, &nis), UpdateResult::kAccepted);
}

TEST(RailEkf, IgnoresReadingsOutsideTheUsableRangeAndImplausibleOnes) {
  RailSensorModel m = LinearSensor(0.0, 1.0, 0.01);
  m.curve = RailCurve::kInverse;  // IR-like: no fixed range margin
  m.params = {0.3, 0.0, 0.0, 0.0};
  m.usable_lo_m = 0.1;
  m.usable_hi_m = 0.8;
  RailBelief b;
  b.x_m = 1.5;
  b.P_m2 = 1e-6;
  double nis = 0.0;
  EXPECT_EQ(RailUpdate(&b, m, 0.2, 0.0, 6.63, &nis), UpdateResult::kOutOfRange);
  b.x_m = 0.5;
  EXPECT_EQ(RailUpdate(&b, m, 8.0, 0.0, 6.63, &nis), UpdateResult::kImplausible);
}

TEST(RailEkf, BlueOfTwoLinearSensorsEqualsTheWeightedMean) {
  const RailSensorModel a = LinearSensor(0.0, 1.0, 0.01), c = LinearSensor(0.0, 1.0, 0.02);
  RailBelief b;
  b.x_m = 1.0;
  b.P_m2 = 1.0;
  BlueAccumulator blue;
  EXPECT_EQ(blue.Add(b, a, 1.01, 0.0, 6.63), UpdateResult::kAccepted);
  EXPECT_EQ(blue.Add(b, c, 1.04, 0.0, 6.63), UpdateResult::kAccepted);
  double nis = 0.0;
  ASSERT_TRUE(blue.Apply(&b, 6.63, &nis));
  const double w1 = 1 / 1e-4, w2 = 1 / 4e-4;
  const double z = (w1 * 1.01 + w2 * 1.04) / (w1 + w2), R = 1 / (w1 + w2);
  const double K = 1.0 / (1.0 + R);
  EXPECT_NEAR(b.x_m, 1.0 + K * (z - 1.0), 1e-12);
  EXPECT_NEAR(b.P_m2, (1 - K) * 1.0, 1e-12);
}

}  // namespace
}  // namespace mcb
