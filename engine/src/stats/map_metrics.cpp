// Map comparison (map_metrics.h): confusion counts, Cohen's kappa, the Moravec-Martin score, and
// the nearest-neighbour error through the exact squared Euclidean distance transform
// (stats/distance_transform.h).
#include "mcb/stats/map_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "mcb/core/input_error.h"
#include "mcb/stats/distance_transform.h"
#include "mcb/core/nan.h"

namespace mcb {
namespace {

double Ratio(double a, double b) { return b > 0.0 ? a / b : kNaN; }

}  // namespace

MapCell ClassifyProbability(double p, const MapThresholds& t) {
  if (p > t.occupied) return MapCell::kOccupied;
  if (p < t.free) return MapCell::kFree;
  return MapCell::kUnknown;
}

MapScores CompareMaps(std::span<const MapCell> truth, std::span<const double> map_probability,
                      int width, int height, double resolution_m, const MapThresholds& thresholds) {
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  MCB_ASSERT(truth.size() == n && map_probability.size() == n, "both maps must have width * height cells");
  double tp = 0, fp = 0, fn = 0, tn = 0, known = 0, score = 0;
  std::vector<char> map_occ(n, 0), truth_occ(n, 0), truth_occ_covered(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const MapCell t = truth[i];
    const MapCell m = ClassifyProbability(map_probability[i], thresholds);
    map_occ[i] = m == MapCell::kOccupied;
    truth_occ[i] = t == MapCell::kOccupied;
    if (t == MapCell::kUnknown) continue;
    ++known;
    const double p = std::clamp(map_probability[i], 1e-12, 1.0 - 1e-12);
    score += 1.0 + std::log2(t == MapCell::kOccupied ? p : 1.0 - p);
    if (m == MapCell::kUnknown) continue;
    const bool to = t == MapCell::kOccupied, mo = m == MapCell::kOccupied;
    truth_occ_covered[i] = to;
    if (to && mo) ++tp;
    else if (mo) ++fp;
    else if (to) ++fn;
    else ++tn;
  }
  const double covered = tp + fp + fn + tn;
  MapScores s{};
  s.truth_known = static_cast<std::uint64_t>(known);
  s.covered = static_cast<std::uint64_t>(covered);
  s.coverage = Ratio(covered, known);
  s.accuracy = Ratio(tp + tn, covered);
  s.precision = Ratio(tp, tp + fp);
  s.recall = Ratio(tp, tp + fn);
  s.iou = Ratio(tp, tp + fp + fn);
  if (covered > 0) {
    const double po = (tp + tn) / covered;
    const double pe = ((tp + fp) * (tp + fn) + (fn + tn) * (fp + tn)) / (covered * covered);
    s.kappa = pe < 1.0 ? (po - pe) / (1.0 - pe) : kNaN;
  } else {
    s.kappa = kNaN;
  }
  s.score = Ratio(score, known);
  s.nn_error_m = kNaN;
  const bool any_map = std::find(map_occ.begin(), map_occ.end(), 1) != map_occ.end();
  const bool any_truth = std::find(truth_occ.begin(), truth_occ.end(), 1) != truth_occ.end();
  const bool any_covered = std::find(truth_occ_covered.begin(), truth_occ_covered.end(), 1) != truth_occ_covered.end();
  if (any_map && any_truth && any_covered) {
    const std::vector<double> to_map = SquaredDistanceTransform(map_occ, width, height);
    const std::vector<double> to_truth = SquaredDistanceTransform(truth_occ, width, height);
    double a = 0, na = 0, b = 0, nb = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (truth_occ_covered[i]) { a += std::sqrt(to_map[i]); ++na; }
      if (map_occ[i]) { b += std::sqrt(to_truth[i]); ++nb; }
    }
    s.nn_error_m = 0.5 * (a / na + b / nb) * resolution_m;
  }
  return s;
}

}  // namespace mcb
