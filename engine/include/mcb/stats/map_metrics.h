#pragma once
// How well a built occupancy map matches the truth map, cell by cell (both on one grid).
//
// Both maps are thresholded as ROS map_server does (trinary): p > occupied_thresh is occupied,
// p < free_thresh is free, anything between (an unobserved cell has p = 0.5) unknown. The truth
// comes already classified. "Known" = free or occupied; "covered" cells are known in both.
//   coverage   = covered / truth-known cells;
//   accuracy   = covered cells whose classes agree / covered;
//   precision, recall, iou of occupied cells over the covered cells (TP / (TP + FP),
//                TP / (TP + FN), TP / (TP + FP + FN));
//   kappa      = Cohen's kappa (1960) of the 2 x 2 occupied/free table over the covered cells:
//                (p_o - p_e) / (1 - p_e), 1 = perfect agreement, 0 = chance;
//   score      = the map score of Moravec and Martin (1994), 1 + log2 of the probability that
//                the map agrees with the truth (p for an occupied truth cell, 1 - p for a free
//                one), summed over the truth-known cells and divided by their number: 1 for a
//                certain, correct map, 0 for an unobserved one (p = 0.5 everywhere), negative
//                when the map is confidently wrong (bounded below by the mapper's clamping);
//   nn_error_m = the mean of two means: from each occupied truth cell that is covered to the
//                nearest occupied map cell, and from each occupied map cell to the nearest
//                occupied truth cell (cell centres; exact Euclidean distance transform,
//                Felzenszwalb and Huttenlocher 2012). NaN when either side has no occupied cell.
// Ratios with a zero denominator are NaN.
#include <cstdint>
#include <span>

namespace mcb {

enum class MapCell : std::uint8_t { kFree, kOccupied, kUnknown };

struct MapThresholds {
  double occupied = 0.65;  // map_server's defaults (and the lab map.yaml's)
  double free = 0.196;
};

// Where a mapping trial scores its built map (the filter field map_alignment). kTrajectory: after
// the rigid motion that best aligns the poses the map was built at with the truth's at the same
// scans (ate_rmse's alignment, trajectory_error.h; Horn 1987): a map's placement in the world is
// fixed only by its start, so a rigid offset is not an error of the map, as it is not of the
// trajectory. kNone: in the frame it was built in (registration error counted too).
enum class MapAlignment { kNone, kTrajectory };

MapCell ClassifyProbability(double p, const MapThresholds& t);

struct MapScores {
  double coverage, accuracy, precision, recall, iou, kappa, score, nn_error_m;
  std::uint64_t truth_known = 0, covered = 0;
};

// truth, map_probability: width * height cells, row-major (the same layout for both).
MapScores CompareMaps(std::span<const MapCell> truth, std::span<const double> map_probability,
                      int width, int height, double resolution_m, const MapThresholds& thresholds);

}  // namespace mcb
