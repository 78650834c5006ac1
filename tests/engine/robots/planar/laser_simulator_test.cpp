// The simulated laser: exact ranges by grid traversal in a small synthetic grid, and the beam
// model's draws keyed by (seed, trial, scan, beam).
#include "mcb/robots/planar/laser_simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "mcb/robots/planar/grid_ray.h"

namespace mcb {
namespace {

// A 40 x 20 grid of 0.1 m cells at the origin, a wall in column 30 (x in [3.0, 3.1)) and row 15.
std::shared_ptr<const OccupancyGrid> Room() {
  const int w = 40, h = 20;
  std::vector<OccupancyGrid::Cell> cells(w * h, OccupancyGrid::Cell::kFree);
  for (int r = 0; r < h; ++r) cells[r * w + 30] = OccupancyGrid::Cell::kOccupied;
  for (int c = 0; c < w; ++c) cells[15 * w + c] = OccupancyGrid::Cell::kOccupied;
  return std::make_shared<const OccupancyGrid>(w, h, 0.1, 0.0, 0.0, std::move(cells));
}

TEST(GridRay, VisitsEveryCellTheRayCrossesInOrder) {
  std::vector<std::pair<int, int>> seen;
  std::vector<double> enter;
  // From (0.5, 0.5) along slope 0.5 to (3.8, 2.15).
  const double dx = 3.0 / std::hypot(3.0, 1.5), dy = 1.5 / std::hypot(3.0, 1.5);
  TraverseGrid(0.5, 0.5, dx, dy, 1.1 * std::hypot(3.0, 1.5), 10, 10, [&](int c, int r, double t0, double) {
    seen.emplace_back(c, r);
    enter.push_back(t0);
    return true;
  });
  const std::vector<std::pair<int, int>> want = {{0, 0}, {1, 0}, {1, 1}, {2, 1}, {3, 1}, {3, 2}};
  EXPECT_EQ(seen, want);
  for (std::size_t i = 1; i < enter.size(); ++i) EXPECT_LT(enter[i - 1], enter[i]);
  // The ray enters column 1 at x = 1, i.e. after 0.5 / dx.
  EXPECT_NEAR(enter[1], 0.5 / dx, 1e-12);
}

TEST(LaserSimulator, TrueRangeIsTheDistanceToTheFirstOccupiedCell) {
  const LaserSimulator laser(Room(), LaserParams{});
  // From (1.05, 0.55) heading +x: the wall's face is at x = 3.0.
  EXPECT_NEAR(laser.TrueRange({1.05, 0.55, 0.0}, 0.0), 1.95, 1e-12);
  // Straight up: the row-15 wall's face is at y = 1.5.
  EXPECT_NEAR(laser.TrueRange({1.05, 0.55, 0.0}, 0.5 * std::numbers::pi), 0.95, 1e-12);
  // 45 degrees: the first occupied cell met is in row 15 (y = 1.5) at x = 2.0.
  EXPECT_NEAR(laser.TrueRange({1.05, 0.55, 0.25 * std::numbers::pi}, 0.0), 0.95 * std::sqrt(2.0), 1e-9);
  // Backwards (-x): nothing occupied before the grid's edge, 1.05 m away, but the max range is 3.5 m.
  EXPECT_NEAR(laser.TrueRange({1.05, 0.55, std::numbers::pi}, 0.0), 3.5, 1e-12);
}

TEST(LaserSimulator, TrueRangeFollowsThePlacementOfTheGrid) {
  // The same room rotated by 90 degrees and moved: a sensor placed with it sees the same ranges.
  const Pose2 placement{5.0, -2.0, 0.5 * std::numbers::pi};
  const LaserSimulator laser(std::make_shared<const OccupancyGrid>(Room()->Placed(placement)), LaserParams{});
  const Pose2 sensor = Compose(placement, Pose2{1.05, 0.55, 0.0});
  EXPECT_NEAR(laser.TrueRange(sensor, 0.0), 1.95, 1e-9);
}

TEST(LaserSimulator, NoiselessScanEqualsTheTrueRanges) {
  LaserParams p;
  p.beams = 16;
  p.sigma_hit_m = 0.0;
  p.z_short = p.z_max = p.z_rand = 0.0;
  const LaserSimulator laser(Room(), p);
  std::vector<double> z(16);
  const Pose2 s{1.05, 0.55, 0.3};
  laser.Scan(s, 1, 2, 3, z);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(z[i], laser.TrueRange(s, laser.beam_angles_rad()[i])) << i;
}

TEST(LaserSimulator, ReadingsArePureInSeedTrialScanAndBeam) {
  LaserParams p;
  p.beams = 64;
  const LaserSimulator laser(Room(), p);
  const Pose2 s{1.05, 0.55, 0.3};
  std::vector<double> a(64), b(64), c(64), d(64);
  laser.Scan(s, 7, 3, 11, a);
  laser.Scan(s, 7, 3, 11, b);
  laser.Scan(s, 7, 3, 12, c);
  laser.Scan(s, 7, 4, 11, d);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(a, d);
}

TEST(LaserSimulator, MixtureFractionsMatchTheNormalisedWeights) {
  // Beam 0 straight at the wall 1.95 m away; max range 3.5 m. Over 20000 scans: the share of
  // max readings is z_max / sum = 0.05 / 1.15 plus the random ones at exactly max (none), and
  // readings within 5 sigma of the truth are the hit share (0.95 / 1.15) plus a little of short
  // and rand. Tolerances: 4 binomial standard errors.
  LaserParams p;
  p.beams = 1;
  p.fov_rad = 1e-6;
  const LaserSimulator laser(Room(), p);
  const int n = 20000;
  int at_max = 0, near_truth = 0;
  std::vector<double> z(1);
  for (int k = 0; k < n; ++k) {
    laser.Scan({1.05, 0.55, 0.0}, 5, 0, static_cast<std::uint32_t>(k), z);
    ASSERT_GE(z[0], 0.0);
    ASSERT_LE(z[0], 3.5);
    at_max += z[0] == 3.5;
    near_truth += std::abs(z[0] - 1.95) < 5 * p.sigma_hit_m;
  }
  const double sum = 1.15;
  const double p_max = 0.05 / sum;
  const double p_near = 0.95 / sum + (0.1 / sum) * (10 * p.sigma_hit_m / 1.95) * 0.5 +
                        (0.05 / sum) * (10 * p.sigma_hit_m / 3.5);
  auto se = [n](double q) { return std::sqrt(q * (1 - q) / n); };
  EXPECT_NEAR(at_max / double(n), p_max, 4 * se(p_max));
  EXPECT_NEAR(near_truth / double(n), p_near, 4 * se(p_near) + 0.005);
}

}  // namespace
}  // namespace mcb
