#include "mcb/robots/planar/camera_offset.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "mcb/core/data_root.h"
#include "mcb/core/random.h"
#include "mcb/robots/planar/beacon_map_reader.h"
#include "mcb/robots/planar/planar_log_reader.h"

namespace mcb {
namespace {

// A synthetic run: the robot drives a circle past four beacons; each step sees every beacon
// through a known camera offset, with small noise.
PlanarRun SyntheticRun(const BeaconMap& map, const Pose2& camera, double noise_m, Rng& rng) {
  PlanarRun run;
  for (int k = 0; k < 400; ++k) {
    const double a = 2.0 * 3.141592653589793 * k / 400.0;
    PlanarStep s;
    s.reference = {2.0 * std::cos(a), 2.0 * std::sin(a), WrapAngle(a + 1.5707963267948966)};
    s.reference_valid = true;
    s.odom = s.reference;
    s.first_sighting = static_cast<std::uint32_t>(run.sightings.size());
    const Pose2 cam = Compose(s.reference, camera);
    for (const auto& b : map.beacons) {
      const Pose2 rel = Between(cam, b.pose);
      run.sightings.push_back({b.id, rel.x_m + noise_m * rng.Normal(),
                               rel.y_m + noise_m * rng.Normal(),
                               WrapAngle(rel.heading_rad + noise_m * rng.Normal())});
      ++s.sighting_count;
    }
    run.steps.push_back(s);
  }
  return run;
}

BeaconMap FourBeacons() {
  BeaconMap map;
  map.beacons = {{0, {4.0, 0.0, 3.0}, Eigen::Matrix3d::Zero()}, {1, {0.0, 4.0, -1.5}, Eigen::Matrix3d::Zero()},
                 {2, {-4.0, 0.0, 0.2}, Eigen::Matrix3d::Zero()}, {3, {0.0, -4.0, 1.4}, Eigen::Matrix3d::Zero()}};
  return map;
}

TEST(CameraOffset, RecoversAKnownOffsetFromASyntheticRun) {
  const BeaconMap map = FourBeacons();
  const Pose2 truth{0.12, -0.03, 0.05};
  Rng rng = MakeStream(7, 0, Purpose::kWorld);
  PlanarRun run = SyntheticRun(map, truth, 0.01, rng);
  // A few gross outliers must not pull the fit (Huber).
  for (std::size_t i = 0; i < run.sightings.size(); i += 97) run.sightings[i].x_m += 2.0;
  const CameraOffsetFit fit = EstimateCameraOffset(run, map);
  ASSERT_TRUE(fit.converged);
  EXPECT_EQ(fit.sightings_used, 1600u);
  // Tolerance: 1 cm noise over 1600 sightings gives sub-millimetre standard errors; 5 mm / 5 mrad
  // leave room for the outliers' residual pull.
  EXPECT_NEAR(fit.camera_in_base.x_m, truth.x_m, 5e-3);
  EXPECT_NEAR(fit.camera_in_base.y_m, truth.y_m, 5e-3);
  EXPECT_NEAR(fit.camera_in_base.heading_rad, truth.heading_rad, 5e-3);
  EXPECT_LT(fit.fitted.range_robust_sigma_m, fit.zero_offset.range_robust_sigma_m);
}

TEST(CameraOffset, SkipsSightingsOfUnknownBeaconsAndInvalidSteps) {
  const BeaconMap map = FourBeacons();
  Rng rng = MakeStream(7, 1, Purpose::kWorld);
  PlanarRun run = SyntheticRun(map, {0.1, 0.0, 0.0}, 0.0, rng);
  run.sightings[0].id = 42;
  run.steps[1].reference_valid = false;
  const CameraOffsetFit fit = EstimateCameraOffset(run, map);
  EXPECT_EQ(fit.sightings_unknown_beacon, 1u);
  EXPECT_EQ(fit.sightings_used, 1600u - 1u - 4u);
}

TEST(CameraOffset, BundledRunGivesASmallOffsetThatShrinksTheResiduals) {
  auto root = DataRoot::Find("");
  ASSERT_TRUE(root.ok()) << Describe(root.error());
  auto run = ReadPlanarLog(*root->ResolveFile("enmt482/planar/data.csv", "t"), "data.csv");
  auto map = ReadBeaconMap(*root->ResolveFile("enmt482/planar/beacon_map.csv", "t"), "beacon_map.csv");
  ASSERT_TRUE(run.ok() && map.ok());
  const CameraOffsetFit fit = EstimateCameraOffset(*run, *map);
  std::printf("camera offset: x %.4f m, y %.4f m, theta %.4f rad (%zu sightings, %zu inliers, "
              "%d iterations)\n", fit.camera_in_base.x_m, fit.camera_in_base.y_m,
              fit.camera_in_base.heading_rad, fit.sightings_used, fit.inliers, fit.iterations);
  for (const auto* st : {&fit.zero_offset, &fit.fitted}) {
    std::printf("  %s: range mean %+.4f rms %.4f robust %.4f m; bearing mean %+.4f rms %.4f robust "
                "%.4f rad; orientation mean %+.4f rms %.4f robust %.4f rad; map rms %.4f m\n",
                st == &fit.fitted ? "fitted" : "zero  ", st->range_mean_m, st->range_rms_m,
                st->range_robust_sigma_m, st->bearing_mean_rad, st->bearing_rms_rad,
                st->bearing_robust_sigma_rad, st->orientation_mean_rad, st->orientation_rms_rad,
                st->orientation_robust_sigma_rad, st->map_position_rms_m);
  }
  EXPECT_TRUE(fit.converged);
  EXPECT_GT(fit.sightings_used, 900u);
  // A TurtleBot camera sits within 0.3 m of the base and looks roughly forward.
  EXPECT_LT(std::hypot(fit.camera_in_base.x_m, fit.camera_in_base.y_m), 0.3);
  EXPECT_LT(std::abs(fit.camera_in_base.heading_rad), 0.2);
  EXPECT_LT(fit.fitted.map_position_rms_m, fit.zero_offset.map_position_rms_m);
}

}  // namespace
}  // namespace mcb
