#pragma once
// Occupancy grid mapping with known poses (Thrun, Burgard and Fox, Probabilistic Robotics,
// ch. 9, Table 9.1): each cell keeps the log odds l = log(p / (1 - p)) of being occupied,
// starting at 0 (p = 0.5, unknown), and every scan adds the inverse sensor model's log odds.
//
// Inverse sensor model, per beam, along the cells the beam crosses (exact traversal,
// robots/planar/grid_ray.h): cells the beam passes through before its reading get
// logit(miss_probability); the cell holding the reading's end point (the point at range
// z + 1e-6 m, so that a reading exactly on a cell boundary belongs to the cell behind it, the
// surface's) gets logit(hit_probability); a reading >= max range marks its whole length free and
// no cell occupied. Values are clamped to [logit(clamp_min), logit(clamp_max)] (OctoMap's
// clamping, Hornung et al. 2013, which also gives the default probabilities).
//
// The map has the geometry and placement of a reference grid (the truth map), so the two
// compare cell by cell. Integrate() allocates nothing.
#include <cstdint>
#include <span>
#include <vector>

#include "mcb/robots/planar/grid_geometry.h"
#include "mcb/robots/planar/occupancy_grid.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

struct LogOddsMapParams {
  double hit_probability = 0.7;   // OctoMap defaults (Hornung et al. 2013, section 5)
  double miss_probability = 0.4;
  double clamp_min = 0.1192;
  double clamp_max = 0.971;
};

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
  float l_hit_, l_miss_, l_min_, l_max_;
  std::vector<float> log_odds_;
};

}  // namespace mcb
