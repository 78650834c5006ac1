#pragma once
// Occupancy grid mapping with known poses (Thrun, Burgard and Fox, Probabilistic Robotics,
// ch. 9, Table 9.1): each cell keeps the log odds l = log(p / (1 - p)) of being occupied,
// starting at 0 (p = 0.5, unknown), and every scan adds the inverse sensor model's log odds.
//
// The inverse sensor model: robots/planar/inverse_sensor_model.h (shared with the SLAM
// particles' tiled maps).
//
// The map has the geometry and placement of a reference grid (the truth map), so the two
// compare cell by cell. Integrate() allocates nothing.
#include <cstdint>
#include <span>
#include <vector>

#include "mcb/robots/planar/grid_geometry.h"
#include "mcb/robots/planar/inverse_sensor_model.h"
#include "mcb/robots/planar/occupancy_grid.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

class LogOddsMap {
 public:
  // The geometry (width, height, resolution, origin, grid_in_map) of `frame`; every cell 0.
  LogOddsMap(const OccupancyGrid& frame, LogOddsMapParams params);

  // Adds one scan taken from `sensor` (map frame): ranges[i] along heading + angles[i].
  // Precondition: ranges.size() == angles.size().
  void Integrate(const Pose2& sensor, std::span<const double> ranges,
                 std::span<const double> angles_rad, double max_range_m);

  const GridGeometry& geometry() const { return geometry_; }
  int width() const { return geometry_.width; }
  int height() const { return geometry_.height; }
  double resolution_m() const { return geometry_.resolution_m; }
  // Row-major, row 0 at the bottom (as OccupancyGrid).
  std::span<const float> log_odds() const { return log_odds_; }
  // p = 1 - 1 / (1 + exp(l)) of every cell.
  std::vector<double> Probabilities() const;

 private:
  GridGeometry geometry_;
  InverseSensorModel model_;
  std::vector<float> log_odds_;
};

}  // namespace mcb
