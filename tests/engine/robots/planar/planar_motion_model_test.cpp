// Motion model: exact noiseless replay of an odometry path, noise moments as the alphas predict,
// heading wrapping at +-pi, and the vectorised sin/cos against libm.
#include "mcb/robots/planar/planar_motion_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "mcb/robots/planar/fast_math.h"

namespace mcb {
namespace {


// A path with turns, a reverse segment, a stop and a crossing of the +-pi heading seam.
std::vector<Pose2> TestPath() {
  std::vector<Pose2> path{{0.0, 0.0, 3.0}};
  for (int k = 1; k < 200; ++k) {
    const Pose2& p = path.back();
    const double v = k < 60 ? 0.05 : (k < 90 ? -0.03 : (k < 100 ? 0.0 : 0.04));
    const double w = k < 120 ? 0.02 : -0.05;
    const double h = WrapAngle(p.heading_rad + w);
    path.push_back({p.x_m + v * std::cos(h), p.y_m + v * std::sin(h), h});
  }
  return path;
}

TEST(PlanarMotionModel, NoiselessOdometryReproducesThePathExactly) {
  const std::vector<Pose2> path = TestPath();
  PlanarParticles p(4);
  p.x_m.setConstant(path[0].x_m);
  p.y_m.setConstant(path[0].y_m);
  p.heading_rad.setConstant(path[0].heading_rad);
  OdometryNoise none{0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  MotionScratch scratch;
  Rng rng = MakeStream(1, 0, Purpose::kFilter);
  for (std::size_t k = 1; k < path.size(); ++k) {
    SampleOdometryMotion(DecomposeOdometry(path[k - 1], path[k]), none, p, scratch, rng);
    for (Eigen::Index i = 0; i < p.size(); ++i) {
      ASSERT_NEAR(p.x_m[i], path[k].x_m, 1e-9) << "step " << k;
      ASSERT_NEAR(p.y_m[i], path[k].y_m, 1e-9) << "step " << k;
      ASSERT_NEAR(AngleDiff(p.heading_rad[i], path[k].heading_rad), 0.0, 1e-9) << "step " << k;
    }
  }
}

TEST(PlanarMotionModel, DecomposeFlipsReverseMotionSoRot1StaysSmall) {
  const Pose2 a{1.0, 2.0, 0.5};
  const Pose2 b{1.0 - 0.1 * std::cos(0.5), 2.0 - 0.1 * std::sin(0.5), 0.55};
  const OdometryIncrement inc = DecomposeOdometry(a, b);
  EXPECT_NEAR(inc.trans_m, -0.1, 1e-12);
  EXPECT_NEAR(inc.rot1_rad, 0.0, 1e-9);
  EXPECT_NEAR(inc.rot2_rad, 0.05, 1e-9);
  const Pose2 c = ApplyIncrement(a, inc);
  EXPECT_NEAR(c.x_m, b.x_m, 1e-12);
  EXPECT_NEAR(c.y_m, b.y_m, 1e-12);
}

// 200000 particles from one pose, one increment: the sampled rot1/trans/rot2 have the standard
// deviations of Thrun Table 5.6 (+ floors). Tolerance 3% on a standard deviation: its relative
// standard error at n = 2e5 is 1/sqrt(2n) = 0.16%, and the small-noise linearisation below
// (x noise = trans noise along the heading) adds < 1%.
TEST(PlanarMotionModel, OdometryNoiseSpreadsParticlesAsTheAlphasPredict) {
  const Eigen::Index n = 200000;
  PlanarParticles p(n);
  p.x_m.setZero();
  p.y_m.setZero();
  p.heading_rad.setZero();
  const OdometryNoise noise{0.01, 0.02, 0.03, 0.004, 0.001, 0.002};
  const OdometryIncrement inc{0.0, 0.5, 0.2};  // straight 0.5 m, then turn 0.2 rad
  MotionScratch scratch;
  Rng rng = MakeStream(7, 0, Purpose::kFilter);
  SampleOdometryMotion(inc, noise, p, scratch, rng);
  const double sd_r1 = std::sqrt(noise.alpha2 * 0.25) + noise.rot_floor_rad;
  const double sd_t = std::sqrt(noise.alpha3 * 0.25 + noise.alpha4 * 0.04) + noise.trans_floor_m;
  const double sd_r2 = std::sqrt(noise.alpha1 * 0.04 + noise.alpha2 * 0.25) + noise.rot_floor_rad;
  auto sd = [](const Eigen::ArrayXd& a) {
    return std::sqrt((a - a.mean()).square().sum() / static_cast<double>(a.size() - 1));
  };
  // E[t cos(e)] = t exp(-sd_r1^2 / 2) for e ~ N(0, sd_r1^2).
  EXPECT_NEAR(p.x_m.mean(), 0.5 * std::exp(-0.5 * sd_r1 * sd_r1),
              5 * sd_t / std::sqrt(static_cast<double>(n)) + 1e-4);
  EXPECT_NEAR(sd(p.x_m) / sd_t, 1.0, 0.03);
  EXPECT_NEAR(sd(p.y_m) / (0.5 * sd_r1), 1.0, 0.03);  // lateral: trans * rot1 noise
  EXPECT_NEAR(sd(p.heading_rad) / std::hypot(sd_r1, sd_r2), 1.0, 0.03);
  EXPECT_NEAR(p.heading_rad.mean(), 0.2, 1e-3);
}

// With scale biases the alphas are the reading's (planar_noise_fit.cpp regresses the reading's
// error on the reading's own rot^2 and trans^2): 200000 particles moved by one reading of a
// straight 0.5 m have the corrected increment's mean (the reading / (1 + bias)) and the
// reading's sigmas / (1 + bias), here the heading sd sqrt(2 alpha2) 0.5 / (1 + rotation_bias).
// Sigmas taken at the corrected increment would make the heading's (1 + rotation_bias) /
// (1 + translation_bias) = 0.82 times that; tolerance 1% (standard error 0.16%).
TEST(PlanarMotionModel, BiasedOdometryNoiseIsTheReadingsInTheCorrectedUnits) {
  const Eigen::Index n = 200000;
  PlanarParticles p(n);
  p.x_m.setZero();
  p.y_m.setZero();
  p.heading_rad.setZero();
  OdometryNoise noise{0.0, 0.02, 0.03, 0.0, 0.0, 0.0};
  noise.translation_bias = 0.10;
  noise.rotation_bias = -0.10;
  const OdometryIncrement reading{0.0, 0.5, 0.0};
  MotionScratch scratch;
  Rng rng = MakeStream(8, 0, Purpose::kFilter);
  SampleOdometryMotion(reading, noise, p, scratch, rng);
  const double sd_rot = std::sqrt(noise.alpha2) * 0.5 / 0.9;   // each of rot1, rot2
  const double sd_t = std::sqrt(noise.alpha3) * 0.5 / 1.1;
  auto sd = [](const Eigen::ArrayXd& a) {
    return std::sqrt((a - a.mean()).square().sum() / static_cast<double>(a.size() - 1));
  };
  EXPECT_NEAR(sd(p.heading_rad) / (std::sqrt(2.0) * sd_rot), 1.0, 0.01);
  EXPECT_NEAR(sd(p.x_m) / sd_t, 1.0, 0.01);
  EXPECT_NEAR(p.x_m.mean(), 0.5 / 1.1 * std::exp(-0.5 * sd_rot * sd_rot), 1e-3);
  const OdometrySigmas s = CorrectedOdometrySigmas(reading, noise);
  EXPECT_NEAR(s.rot1_rad, sd_rot, 1e-15);
  EXPECT_NEAR(s.trans_m, sd_t, 1e-15);
}

TEST(PlanarMotionModel, WrapHeadingsFoldsIntoHalfOpenInterval) {
  Eigen::ArrayXd h(8);
  h << std::numbers::pi, -std::numbers::pi, 3 * std::numbers::pi, -3 * std::numbers::pi, std::numbers::pi - 1e-12, -std::numbers::pi + 1e-12, 7.0, -7.0;
  WrapHeadings(h);
  for (Eigen::Index i = 0; i < h.size(); ++i) {
    EXPECT_GE(h[i], -std::numbers::pi);
    EXPECT_LT(h[i], std::numbers::pi);
  }
  EXPECT_EQ(h[0], -std::numbers::pi);
  EXPECT_EQ(h[1], -std::numbers::pi);
  EXPECT_NEAR(h[4], std::numbers::pi - 1e-12, 1e-15);
  EXPECT_NEAR(h[6], 7.0 - 2 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(h[7], -7.0 + 2 * std::numbers::pi, 1e-12);
}

TEST(PlanarMotionModel, DecomposeAcrossThePiSeamGivesASmallTurn) {
  const Pose2 a{0.0, 0.0, std::numbers::pi - 0.01}, b{0.0, 0.0, -std::numbers::pi + 0.01};
  const OdometryIncrement inc = DecomposeOdometry(a, b);
  EXPECT_NEAR(inc.rot1_rad + inc.rot2_rad, 0.02, 1e-12);
}

TEST(FastMath, SinCosMatchesLibmToAFewUlp) {
  std::vector<double> a;
  for (int i = -20000; i <= 20000; ++i) a.push_back(i * 0.00731);
  a.push_back(std::numbers::pi);
  a.push_back(-std::numbers::pi);
  a.push_back(1e5);
  std::vector<double> s(a.size()), c(a.size());
  SinCos(a.data(), s.data(), c.data(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_NEAR(s[i], std::sin(a[i]), 1e-14) << a[i];
    ASSERT_NEAR(c[i], std::cos(a[i]), 1e-14) << a[i];
  }
}

// Mean 0, variance 1, and the tail beyond the ziggurat's base (3.44) has its normal mass
// (2.9e-4). n = 1e6: standard errors 1e-3 (mean), 1.4e-3 (variance); tolerances ~4 sigma.
TEST(FastMath, ZigguratNormalsHaveStandardMoments) {
  const std::size_t n = 1000000;
  std::vector<double> z(n);
  Rng rng = MakeStream(3, 0, Purpose::kFilter);
  FillStandardNormal(rng, z.data(), n);
  double sum = 0, sq = 0, tail = 0, q4 = 0;
  for (double v : z) {
    sum += v;
    sq += v * v;
    q4 += v * v * v * v;
    if (std::abs(v) > 3.442619855899) tail += 1;
  }
  const double dn = static_cast<double>(n);
  EXPECT_NEAR(sum / dn, 0.0, 4e-3);
  EXPECT_NEAR(sq / dn, 1.0, 6e-3);
  EXPECT_NEAR(q4 / dn, 3.0, 0.04);
  EXPECT_NEAR(tail / dn, 5.76e-4, 1.2e-4);  // two-sided P(|Z| > 3.4426)
}

}  // namespace
}  // namespace mcb
