#include <gtest/gtest.h>

#include "mcb/robots/planar/reference_cleaning.h"

namespace mcb {
namespace {

// A straight drive at 3 cm per step; odometry exact, in its own frame (rotated and shifted).
PlanarRun StraightRun() {
  PlanarRun run;
  const Pose2 odom_frame{5.0, -2.0, 0.7};
  for (int k = 0; k < 500; ++k) {
    PlanarStep s;
    s.reference = {0.03 * k, 0.0, 0.0};
    s.reference_valid = true;
    s.odom = Compose(Inverse(odom_frame), s.reference);
    run.steps.push_back(s);
  }
  return run;
}

TEST(ReferenceCleaning, JumpAndGlitchRulesExcludeTheInjectedSteps) {
  PlanarRun run = StraightRun();
  for (int k = 100; k < 110; ++k) run.steps[k].reference.y_m += 3.0;         // 2 m rule
  for (int k = 200; k < 205; ++k) run.steps[k].reference.y_m += 0.5;         // position glitch
  for (int k = 300; k < 311; ++k) run.steps[k].reference.heading_rad = 3.0;  // heading flip
  const PlanarRun out = PreparePlanarRun(run, ReferenceCleaningOptions{});
  EXPECT_EQ(out.reference_jumps_excluded, 10u);
  EXPECT_EQ(out.reference_glitches_excluded, 16u);
  for (int k = 0; k < 500; ++k) {
    const bool bad = (k >= 100 && k < 110) || (k >= 200 && k < 205) || (k >= 300 && k < 311);
    EXPECT_EQ(out.steps[k].reference_valid, !bad) << k;
  }
  // Excluded steps are filled in from odometry: back on the line.
  EXPECT_NEAR(out.steps[202].reference.y_m, 0.0, 1e-9);
}

TEST(ReferenceCleaning, OdometryPoseZeroLandsOnSlamPoseZero) {
  const PlanarRun out = PreparePlanarRun(StraightRun(), ReferenceCleaningOptions{});
  EXPECT_NEAR(out.steps[0].odom.x_m, out.steps[0].reference.x_m, 1e-12);
  EXPECT_NEAR(out.steps[0].odom.y_m, out.steps[0].reference.y_m, 1e-12);
  EXPECT_NEAR(out.steps[499].odom.x_m, out.steps[499].reference.x_m, 1e-9);
  EXPECT_NEAR(out.steps[499].odom.heading_rad, 0.0, 1e-12);
}

TEST(ReferenceCleaning, LastingCorrectionReanchorsInsteadOfExcludingTheRest) {
  PlanarRun run = StraightRun();
  for (int k = 150; k < 500; ++k) run.steps[k].reference.y_m += 0.5;  // permanent shift
  const PlanarRun out = PreparePlanarRun(run, ReferenceCleaningOptions{});
  EXPECT_TRUE(out.steps[499].reference_valid);
  EXPECT_LE(out.reference_glitches_excluded, 101u);
}

}  // namespace
}  // namespace mcb
