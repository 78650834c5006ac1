#pragma once
// An occupancy grid in the ROS map_server format: a YAML file (image, resolution, origin, negate,
// occupied_thresh, free_thresh) and a binary PGM image (P5, maxval <= 255). Map frame, metres.
//
// Cell classes follow map_server (trinary mode): with negate = 0 a pixel value v has occupancy
// probability p = (255 - v) / 255 (negate = 1: p = v / 255); p > occupied_thresh is occupied,
// p < free_thresh is free, anything between is unknown. Image row 0 is the top of the map (the
// largest y); cell (col, row) covers x in [origin_x + col * res, origin_x + (col + 1) * res) and
// y in [origin_y + (height - 1 - row) * res, ...). A non-zero origin yaw is rejected.
//
// The grid's own frame need not be the beacon map's: `grid_in_map` (identity unless set, e.g.
// from robots/planar/grid_alignment.h) places it in the map frame. At/IsFree/CellCentre/SampleFree take
// and return MAP-frame coordinates; origin_* and the cell indices are in the grid's frame.
//
// Bad input (missing key, bad number, image not P5, truncated pixels, image path leaving the
// YAML's directory) returns an InputError naming the file (and line for YAML keys).
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "mcb/core/input_error.h"
#include "mcb/core/random.h"
#include "mcb/robots/planar/grid_geometry.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

class OccupancyGrid {
 public:
  enum class Cell : std::uint8_t { kFree, kOccupied, kUnknown };

  // cells: width * height classes, row-major with row 0 at the BOTTOM (smallest y).
  OccupancyGrid(int width, int height, double resolution_m, double origin_x_m, double origin_y_m,
                std::vector<Cell> cells);

  // Size, resolution, origin and placement (grid_geometry.h: the map-point-to-cell lookup).
  const GridGeometry& geometry() const { return geometry_; }
  int width() const { return geometry_.width; }
  int height() const { return geometry_.height; }
  double resolution_m() const { return geometry_.resolution_m; }
  double origin_x_m() const { return geometry_.origin_x_m; }
  double origin_y_m() const { return geometry_.origin_y_m; }
  const Pose2& grid_in_map() const { return geometry_.grid_in_map; }
  // A copy of this grid placed in the map frame at `grid_in_map`.
  OccupancyGrid Placed(const Pose2& grid_in_map) const;
  // All cells, row-major with row 0 at the bottom.
  const std::vector<Cell>& cells() const { return cells_; }
  // The class of cell (col, row from the bottom); kUnknown outside.
  Cell CellAt(int col, int row) const;

  // The class of the cell holding (x_m, y_m); kUnknown outside the grid.
  Cell At(double x_m, double y_m) const;
  bool IsFree(double x_m, double y_m) const { return At(x_m, y_m) == Cell::kFree; }

  // Indices (row * width + col, row from the bottom) of the free cells, ascending.
  const std::vector<std::uint32_t>& free_cells() const { return free_cells_; }
  // Centre of cell `index` in the map frame.
  std::pair<double, double> CellCentre(std::uint32_t index) const;
  double free_area_m2() const;

  // A point uniform over the free space: a free cell uniformly, then uniform inside it.
  // Precondition: free_cells() is not empty (ReadOccupancyGrid guarantees it).
  std::pair<double, double> SampleFree(Rng& rng) const;

 private:
  GridGeometry geometry_;
  std::vector<Cell> cells_;
  std::vector<std::uint32_t> free_cells_;
};

// Reads map.yaml and the image it names (relative to the YAML's directory).
Expected<OccupancyGrid> ReadOccupancyGrid(const std::filesystem::path& yaml_path,
                                          std::string display_name);

}  // namespace mcb
