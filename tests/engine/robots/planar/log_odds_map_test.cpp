// The log-odds mapper: one beam's update along the cells it crosses, max-range readings, the
// clamping, and no allocation per scan (counted through the replaceable operator new).
#include "mcb/robots/planar/log_odds_map.h"

#include <memory>

#include "mcb/robots/planar/laser_simulator.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// Counts every allocation of this test binary (the replaceable global operator new).
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace mcb {
namespace {

OccupancyGrid Frame() {
  return OccupancyGrid(20, 10, 0.1, 0.0, 0.0, std::vector<OccupancyGrid::Cell>(200, OccupancyGrid::Cell::kFree));
}

float At(const LogOddsMap& m, int col, int row) { return m.log_odds()[static_cast<std::size_t>(row * m.width() + col)]; }

// A reading measures where matter begins: the cells the beam leaves before it are freed, the
// cell half a cell behind it is marked (inverse_sensor_model.h), the cell between gets nothing.
TEST(LogOddsMap, ABeamFreesTheCellsBeforeItsEndAndMarksTheCellHalfACellBehindIt) {
  LogOddsMap map(Frame(), LogOddsMapParams{});
  const std::vector<double> angle = {0.0}, range = {0.9};  // from x = 0.05 to 0.95: in cell 9
  map.Integrate({0.05, 0.55, 0.0}, range, angle, 3.0);
  const float miss = std::log(0.4F / 0.6F), hit = std::log(0.7F / 0.3F);
  for (int c = 0; c < 9; ++c) EXPECT_NEAR(At(map, c, 5), miss, 1e-6) << c;
  EXPECT_EQ(At(map, 9, 5), 0.0F);  // holds the end point, the beam leaves it after the reading
  EXPECT_NEAR(At(map, 10, 5), hit, 1e-6);  // holds x = 1.0, the half cell behind
  EXPECT_EQ(At(map, 11, 5), 0.0F);
  EXPECT_EQ(At(map, 5, 4), 0.0F);
}

// A surface on a cell side (every surface of a grid world): the readings around it, short or
// long by up to almost half a cell, all mark the cell behind the side and never the free one in
// front (which marking the end point's cell did for every short one).
TEST(LogOddsMap, ReadingsAroundACellSideAllMarkTheCellBehindIt) {
  for (const double error : {0.0, -0.0005, 0.0005, -0.02, 0.02, -0.045, 0.045}) {
    LogOddsMap map(Frame(), LogOddsMapParams{});
    const std::vector<double> angle = {0.0}, range = {0.95 + error};  // the side at x = 1.0
    map.Integrate({0.05, 0.55, 0.0}, range, angle, 3.0);
    EXPECT_LE(At(map, 9, 5), 0.0F) << error;
    EXPECT_GT(At(map, 10, 5), 0.0F) << error;
    EXPECT_EQ(At(map, 11, 5), 0.0F) << error;
    if (error != 0.0) {
      EXPECT_EQ(At(map, 9, 5) < 0.0F, error > 0.0) << error;  // freed when the beam leaves it
    }
  }
}

TEST(LogOddsMap, AMaxRangeReadingClearsItsLengthAndMarksNothing) {
  LogOddsMap map(Frame(), LogOddsMapParams{});
  const std::vector<double> angle = {0.0}, range = {0.5};
  map.Integrate({0.05, 0.55, 0.0}, range, angle, 0.5);
  for (int c = 0; c < 20; ++c) EXPECT_LE(At(map, c, 5), 0.0F) << c;
  EXPECT_LT(At(map, 4, 5), 0.0F);
}

TEST(LogOddsMap, ValuesStayInsideTheClamp) {
  LogOddsMap map(Frame(), LogOddsMapParams{});
  const std::vector<double> angle = {0.0}, range = {0.9};
  for (int i = 0; i < 100; ++i) map.Integrate({0.05, 0.55, 0.0}, range, angle, 3.0);
  EXPECT_NEAR(At(map, 10, 5), std::log(0.971F / 0.029F), 1e-4);
  EXPECT_NEAR(At(map, 0, 5), std::log(0.1192F / 0.8808F), 1e-4);
}

TEST(LogOddsMap, SimulatingAndIntegratingAScanAllocateNothing) {
  LogOddsMap map(Frame(), LogOddsMapParams{});
  const LaserSimulator laser(std::make_shared<const OccupancyGrid>(Frame()), LaserParams{});
  std::vector<double> ranges(laser.beam_angles_rad().size());
  const long before = g_allocations.load();
  for (std::uint32_t k = 0; k < 10; ++k) {
    const Pose2 pose{1.0, 0.5, 0.1 * k};
    laser.Scan(pose, 1, 0, k, ranges);
    map.Integrate(pose, ranges, laser.beam_angles_rad(), laser.params().max_range_m);
  }
  EXPECT_EQ(g_allocations.load(), before);
  EXPECT_NE(map.log_odds()[15], 0.0F);  // the scans did update the map
  const auto counted = std::make_unique<std::vector<double>>(100);  // and the counter counts
  EXPECT_GE(g_allocations.load(), before + 2);
}

}  // namespace
}  // namespace mcb
