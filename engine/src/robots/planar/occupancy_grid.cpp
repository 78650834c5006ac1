// The occupancy grid (its reader: occupancy_grid_reader.cpp).
#include "mcb/robots/planar/occupancy_grid.h"

#include <cmath>
#include <optional>
#include <utility>

namespace mcb {

OccupancyGrid::OccupancyGrid(int width, int height, double resolution_m, double origin_x_m,
                             double origin_y_m, std::vector<Cell> cells)
    : geometry_{width, height, resolution_m, origin_x_m, origin_y_m, Pose2{}}, cells_(std::move(cells)) {
  MCB_ASSERT(width > 0 && height > 0 && resolution_m > 0.0, "grid must be non-empty");
  MCB_ASSERT(cells_.size() == geometry_.cell_count(), "cells must hold width * height entries");
  for (std::size_t i = 0; i < cells_.size(); ++i)
    if (cells_[i] == Cell::kFree) free_cells_.push_back(static_cast<std::uint32_t>(i));
}

OccupancyGrid OccupancyGrid::Placed(const Pose2& grid_in_map) const {
  OccupancyGrid g = *this;
  g.geometry_.grid_in_map = grid_in_map;
  return g;
}

OccupancyGrid::Cell OccupancyGrid::CellAt(int col, int row) const {
  if (col < 0 || col >= width() || row < 0 || row >= height()) return Cell::kUnknown;
  return cells_[static_cast<std::size_t>(row) * static_cast<std::size_t>(width()) +
                static_cast<std::size_t>(col)];
}

OccupancyGrid::Cell OccupancyGrid::At(double x_m, double y_m) const {
  const std::optional<std::size_t> i = geometry_.IndexAt(x_m, y_m);
  return i ? cells_[*i] : Cell::kUnknown;
}

std::pair<double, double> OccupancyGrid::CellCentre(std::uint32_t index) const {
  return geometry_.PointInCell(index, 0.5, 0.5);
}

double OccupancyGrid::free_area_m2() const {
  return static_cast<double>(free_cells_.size()) * resolution_m() * resolution_m();
}

std::pair<double, double> OccupancyGrid::SampleFree(Rng& rng) const {
  MCB_ASSERT(!free_cells_.empty(), "SampleFree needs at least one free cell");
  const std::uint32_t index = free_cells_[rng.Below(free_cells_.size())];
  // Uniform inside the cell, strictly so that the point maps back to it.
  const double fx = 1e-9 + (1.0 - 2e-9) * rng.Uniform(), fy = 1e-9 + (1.0 - 2e-9) * rng.Uniform();
  return geometry_.PointInCell(index, fx, fy);
}

}  // namespace mcb
