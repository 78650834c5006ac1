#pragma once
// The geometry of a regular 2-D grid and its placement in the map frame: the one place where a
// map point becomes a cell. Cell (col, row) covers x in [origin_x + col * res, origin_x + (col +
// 1) * res) and y in [origin_y + row * res, ...) of the GRID's frame (row 0 at the bottom), and
// `grid_in_map` places that frame in the map frame (identity unless placed). Cell indices are
// row-major, row * width + col. Units m, rad.
//
// OccupancyGrid, DistanceField, LogOddsMap, the laser simulator and the grid alignment all use
// these lookups, so they agree on which cell holds a point (the floor of the point's grid-frame
// coordinates in cells; a point outside [0, width) x [0, height) has no cell).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>

#include "mcb/robots/planar/planar_types.h"

namespace mcb {

struct GridGeometry {
  int width = 0, height = 0;
  double resolution_m = 0.0, origin_x_m = 0.0, origin_y_m = 0.0;
  Pose2 grid_in_map;  // identity unless placed

  std::size_t cell_count() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  bool placed() const {
    return grid_in_map.x_m != 0.0 || grid_in_map.y_m != 0.0 || grid_in_map.heading_rad != 0.0;
  }

  // A map-frame point in the grid's frame (m).
  std::pair<double, double> ToGrid(double x_m, double y_m) const {
    if (!placed()) return {x_m, y_m};
    const Pose2 g = Between(grid_in_map, Pose2{x_m, y_m, 0.0});
    return {g.x_m, g.y_m};
  }
  // A map-frame pose in the grid's frame with its position in CELLS from the origin (the start
  // of a ray walk, grid_ray.h); the heading in the grid's frame.
  Pose2 PoseInCells(const Pose2& map_pose) const {
    const Pose2 p = Between(grid_in_map, map_pose);
    return {(p.x_m - origin_x_m) / resolution_m, (p.y_m - origin_y_m) / resolution_m, p.heading_rad};
  }
  // The index of the cell holding grid-frame point (gx_m, gy_m); nullopt outside (or NaN).
  std::optional<std::size_t> IndexAtGridPoint(double gx_m, double gy_m) const {
    const double cx = std::floor((gx_m - origin_x_m) / resolution_m);
    const double cy = std::floor((gy_m - origin_y_m) / resolution_m);
    if (!(cx >= 0.0 && cx < width && cy >= 0.0 && cy < height)) return std::nullopt;
    return static_cast<std::size_t>(cy) * static_cast<std::size_t>(width) + static_cast<std::size_t>(cx);
  }
  // The index of the cell holding map point (x_m, y_m); nullopt outside the grid.
  std::optional<std::size_t> IndexAt(double x_m, double y_m) const {
    const auto [gx, gy] = ToGrid(x_m, y_m);
    return IndexAtGridPoint(gx, gy);
  }
  // The map-frame point at fractions (fx, fy) in [0, 1) of cell `index` (0.5, 0.5: its centre).
  std::pair<double, double> PointInCell(std::uint32_t index, double fx, double fy) const {
    const auto col = static_cast<int>(index % static_cast<std::uint32_t>(width));
    const auto row = static_cast<int>(index / static_cast<std::uint32_t>(width));
    const Pose2 g{origin_x_m + (col + fx) * resolution_m, origin_y_m + (row + fy) * resolution_m, 0.0};
    if (!placed()) return {g.x_m, g.y_m};
    const Pose2 m = Compose(grid_in_map, g);
    return {m.x_m, m.y_m};
  }
};

}  // namespace mcb
