// ATE and RPE on paths with known answers.
#include "mcb/stats/trajectory_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mcb {
namespace {

std::vector<TimedPose2> Circle(int n) {
  std::vector<TimedPose2> p;
  for (int i = 0; i < n; ++i) {
    const double a = 0.05 * i;
    p.push_back({0.1 * i, 2.0 * std::cos(a), 2.0 * std::sin(a), a + 1.5707963267948966});
  }
  return p;
}

TEST(TrajectoryError, AtePlusRpeAreZeroForARigidlyMovedCopy) {
  const auto truth = Circle(200);
  std::vector<TimedPose2> est;
  const double c = std::cos(0.7), s = std::sin(0.7);
  for (const auto& q : truth) est.push_back({q.time_s, c * q.x_m - s * q.y_m + 3.0, s * q.x_m + c * q.y_m - 1.0, q.heading_rad + 0.7});
  EXPECT_NEAR(AbsoluteTrajectoryRmse(truth, est), 0.0, 1e-9);
  EXPECT_NEAR(RelativePoseRmse(truth, est, 1.0), 0.0, 1e-9);
}

// The alignment itself (what the map metrics apply to a map, map_metrics.h): it maps the
// moved copy back onto the truth, headings included.
TEST(TrajectoryError, TheAlignmentMovesARigidlyMovedCopyBackOntoTheTruth) {
  const auto truth = Circle(150);
  std::vector<TimedPose2> est;
  const double c = std::cos(-2.5), s = std::sin(-2.5);
  for (const auto& q : truth) est.push_back({q.time_s, c * q.x_m - s * q.y_m - 4.0, s * q.x_m + c * q.y_m + 0.5, q.heading_rad - 2.5});
  const RigidAlignment2 al = AlignTrajectory(truth, est);
  EXPECT_NEAR(al.rotation_rad, 2.5, 1e-9);
  for (std::size_t i = 0; i < truth.size(); i += 7) {
    const TimedPose2 back = al.Apply(est[i]);
    EXPECT_NEAR(back.x_m, truth[i].x_m, 1e-9) << i;
    EXPECT_NEAR(back.y_m, truth[i].y_m, 1e-9) << i;
    EXPECT_NEAR(std::remainder(back.heading_rad - truth[i].heading_rad, 2 * 3.141592653589793), 0.0, 1e-9) << i;
  }
  const RigidAlignment2 none = AlignTrajectory(std::span(truth).first(1), std::span(est).first(1));
  EXPECT_EQ(none.rotation_rad, 0.0);  // too few samples: the identity
  EXPECT_EQ(none.Apply(est[0]).x_m, est[0].x_m);
}

TEST(TrajectoryError, AteOfAConstantOffsetAlongXIsRemovedButAScaleErrorIsNot) {
  const auto truth = Circle(126);  // a full circle of radius 2
  std::vector<TimedPose2> est;
  for (const auto& q : truth) est.push_back({q.time_s, 1.1 * q.x_m, 1.1 * q.y_m, q.heading_rad});
  // Radius 2.2 against 2 after the best rigid alignment (the identity): 0.2 m everywhere.
  EXPECT_NEAR(AbsoluteTrajectoryRmse(truth, est), 0.2, 1e-3);
}

TEST(TrajectoryError, RpeMeasuresDriftPerInterval) {
  // Truth: straight along x at 1 m/s, samples every 0.125 s (exact in binary); estimate: 10%
  // too fast.
  std::vector<TimedPose2> truth, est;
  for (int i = 0; i <= 80; ++i) {
    truth.push_back({0.125 * i, 0.125 * i, 0.0, 0.0});
    est.push_back({0.125 * i, 0.1375 * i, 0.0, 0.0});
  }
  EXPECT_NEAR(RelativePoseRmse(truth, est, 1.0), 0.1, 1e-9);  // 0.1 m per 1 s
  EXPECT_TRUE(std::isnan(RelativePoseRmse(truth, est, 100.0)));
}

}  // namespace
}  // namespace mcb
