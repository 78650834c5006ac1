#include "mcb/robots/planar/reference_scatter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "mcb/core/data_root.h"
#include "mcb/core/random.h"
#include "mcb/robots/planar/planar_log_reader.h"

namespace mcb {
namespace {

// A loop driven at 0.2 m/s and 0.1 rad/s, 10 steps per second; exact odometry in the map frame
// except a slow heading drift (1e-4 rad per step), and a SLAM reference with white noise of the
// given sigmas.
PlanarRun NoisyReferenceRun(double sigma_xy_m, double sigma_heading_rad, std::uint64_t seed) {
  PlanarRun run;
  Rng rng = MakeStream(seed, 0, Purpose::kWorld);
  Pose2 truth{1.0, 2.0, 0.3}, odom = truth;
  const Pose2 step{0.02, 0.0, 0.01}, drift{0.0, 0.0, 1e-4};
  for (int k = 0; k < 3000; ++k) {
    PlanarStep s;
    s.time_s = 0.1 * k;
    s.reference = {truth.x_m + rng.Normal(0.0, sigma_xy_m), truth.y_m + rng.Normal(0.0, sigma_xy_m),
                   WrapAngle(truth.heading_rad + rng.Normal(0.0, sigma_heading_rad))};
    s.reference_valid = k % 50 != 7;  // some excluded steps, left out
    s.odom = odom;
    run.steps.push_back(s);
    truth = Compose(truth, step);
    odom = Compose(Compose(odom, step), drift);
  }
  return run;
}

TEST(ReferenceScatter, RecoversTheSigmasOfAWhiteReferenceError) {
  const ReferenceScatter s = EstimateReferenceScatter(NoisyReferenceRun(0.03, 0.02, 1), ReferenceScatterOptions{});
  ASSERT_GT(s.residuals, 2800u);
  // ~2900 residuals: a robust sigma's relative standard error is about 1.1 / sqrt(2 n) = 1.5%;
  // the odometry drift over +-2 s adds well under 1%.
  EXPECT_NEAR(std::sqrt(s.covariance(0, 0)), 0.03, 0.03 * 0.06);
  EXPECT_NEAR(std::sqrt(s.covariance(1, 1)), 0.03, 0.03 * 0.06);
  EXPECT_NEAR(std::sqrt(s.covariance(2, 2)), 0.02, 0.02 * 0.06);
  EXPECT_EQ(s.covariance(0, 1), 0.0);
}

TEST(ReferenceScatter, AnExactReferenceHasAlmostNone) {
  const ReferenceScatter s = EstimateReferenceScatter(NoisyReferenceRun(0.0, 0.0, 2), ReferenceScatterOptions{});
  ASSERT_GT(s.residuals, 0u);
  // Only the odometry's heading drift over the window shows (1e-4 rad per step, +-20 steps).
  EXPECT_LT(std::sqrt(s.covariance(0, 0)), 2e-3);
  EXPECT_LT(std::sqrt(s.covariance(2, 2)), 2e-3);
}

TEST(ReferenceScatter, TooFewGoodStepsEstimateNothing) {
  PlanarRun run = NoisyReferenceRun(0.03, 0.02, 3);
  run.steps.resize(8);
  const ReferenceScatter s = EstimateReferenceScatter(run, ReferenceScatterOptions{});
  EXPECT_EQ(s.residuals, 0u);
  EXPECT_EQ(s.covariance(0, 0), 0.0);
}

TEST(ReferenceScatter, TheRecordedLabRunCarriesItsSlamScatter) {
  auto root = DataRoot::Find("");
  ASSERT_TRUE(root.ok()) << Describe(root.error());
  auto file = root->ResolveFile("enmt482/planar/data.csv", "test");
  ASSERT_TRUE(file.ok()) << Describe(file.error());
  auto run = ReadPlanarLog(*file, "data.csv");
  ASSERT_TRUE(run.ok()) << Describe(run.error());
  ASSERT_TRUE(run->reference_error_known);
  const Eigen::Matrix3d& R = run->reference_covariance;
  std::cout << "SLAM reference scatter on data.csv: sigma x " << std::sqrt(R(0, 0)) << " m, y "
            << std::sqrt(R(1, 1)) << " m, heading " << std::sqrt(R(2, 2)) << " rad\n";
  // RTAB-Map's pose on this run: centimetres and about a degree, not zero and not the
  // decimetres the cleaning rules exclude.
  for (int i = 0; i < 2; ++i) {
    EXPECT_GT(std::sqrt(R(i, i)), 0.002) << i;
    EXPECT_LT(std::sqrt(R(i, i)), 0.1) << i;
  }
  EXPECT_GT(std::sqrt(R(2, 2)), 0.001);
  EXPECT_LT(std::sqrt(R(2, 2)), 0.1);
}

}  // namespace
}  // namespace mcb
