// Map comparison: hand-counted confusion tables, the Moravec-Martin score's end points, and the
// nearest-neighbour error of a wall shifted by a known number of cells.
#include "mcb/stats/map_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mcb {
namespace {

using enum MapCell;

TEST(MapMetrics, APerfectCertainMapScoresOneEverywhere) {
  const std::vector<MapCell> truth = {kFree, kOccupied, kFree, kUnknown, kOccupied, kFree};
  const std::vector<double> p = {0.0, 1.0, 0.0, 0.5, 1.0, 0.0};
  const MapScores s = CompareMaps(truth, p, 3, 2, 0.05, {});
  EXPECT_EQ(s.truth_known, 5u);
  EXPECT_EQ(s.covered, 5u);
  EXPECT_DOUBLE_EQ(s.coverage, 1.0);
  EXPECT_DOUBLE_EQ(s.accuracy, 1.0);
  EXPECT_DOUBLE_EQ(s.iou, 1.0);
  EXPECT_DOUBLE_EQ(s.kappa, 1.0);
  EXPECT_NEAR(s.score, 1.0, 1e-9);  // probabilities are clamped to [1e-12, 1 - 1e-12] for the log
  EXPECT_DOUBLE_EQ(s.nn_error_m, 0.0);
}

TEST(MapMetrics, AnUnobservedMapScoresZeroAndCoversNothing) {
  const std::vector<MapCell> truth = {kFree, kOccupied, kFree, kFree};
  const std::vector<double> p(4, 0.5);
  const MapScores s = CompareMaps(truth, p, 2, 2, 0.05, {});
  EXPECT_DOUBLE_EQ(s.coverage, 0.0);
  EXPECT_DOUBLE_EQ(s.score, 0.0);
  EXPECT_TRUE(std::isnan(s.kappa));
  EXPECT_TRUE(std::isnan(s.nn_error_m));
}

TEST(MapMetrics, KappaAndIouMatchAHandCountedTable) {
  // 10 covered cells: TP 3, FP 1, FN 2, TN 4 (one truth-unknown cell and one unobserved cell left out).
  std::vector<MapCell> truth;
  std::vector<double> p;
  auto add = [&](MapCell t, double q, int n) { for (int i = 0; i < n; ++i) { truth.push_back(t); p.push_back(q); } };
  add(kOccupied, 0.9, 3);
  add(kFree, 0.9, 1);
  add(kOccupied, 0.1, 2);
  add(kFree, 0.1, 4);
  add(kUnknown, 0.9, 1);
  add(kFree, 0.5, 1);
  const MapScores s = CompareMaps(truth, p, 12, 1, 0.05, {});
  EXPECT_EQ(s.covered, 10u);
  EXPECT_DOUBLE_EQ(s.coverage, 10.0 / 11.0);
  EXPECT_DOUBLE_EQ(s.accuracy, 0.7);
  EXPECT_DOUBLE_EQ(s.precision, 0.75);
  EXPECT_DOUBLE_EQ(s.recall, 0.6);
  EXPECT_DOUBLE_EQ(s.iou, 0.5);
  const double po = 0.7, pe = (4.0 * 5.0 + 6.0 * 5.0) / 100.0;  // rows (map): 4 occ, 6 free; truth: 5, 5
  EXPECT_NEAR(s.kappa, (po - pe) / (1 - pe), 1e-12);
  // Moravec-Martin: per known cell 1 + log2(P(agree)), over the 11 known cells.
  const double want = (3 * (1 + std::log2(0.9)) + 1 * (1 + std::log2(0.1)) + 2 * (1 + std::log2(0.1)) +
                       4 * (1 + std::log2(0.9)) + 0.0) / 11.0;
  EXPECT_NEAR(s.score, want, 1e-12);
}

TEST(MapMetrics, NearestNeighbourErrorOfAWallShiftedByTwoCells) {
  // Truth: a vertical wall in column 3 of a 10 x 10 grid; map: the same wall in column 5, all
  // other cells free in both. Every wall cell is 2 cells from the other wall: 2 * 0.05 m.
  const int w = 10, h = 10;
  std::vector<MapCell> truth(w * h, kFree);
  std::vector<double> p(w * h, 0.0);
  for (int r = 0; r < h; ++r) {
    truth[r * w + 3] = kOccupied;
    p[r * w + 5] = 1.0;
  }
  const MapScores s = CompareMaps(truth, p, w, h, 0.05, {});
  EXPECT_NEAR(s.nn_error_m, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(s.iou, 0.0);
}

TEST(MapMetrics, ThresholdsFollowMapServer) {
  const MapThresholds t;  // 0.65 / 0.196
  EXPECT_EQ(ClassifyProbability(0.66, t), kOccupied);
  EXPECT_EQ(ClassifyProbability(0.65, t), kUnknown);
  EXPECT_EQ(ClassifyProbability(0.5, t), kUnknown);
  EXPECT_EQ(ClassifyProbability(0.19, t), kFree);
}

}  // namespace
}  // namespace mcb
