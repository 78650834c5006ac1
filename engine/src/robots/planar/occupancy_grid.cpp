// The occupancy grid (its reader: occupancy_grid_reader.cpp).
#include "mcb/robots/planar/occupancy_grid.h"

#include <cmath>
#include <utility>

namespace mcb {

OccupancyGrid::OccupancyGrid(int width, int height, double resolution_m, double origin_x_m,
                             double origin_y_m, std::vector<Cell> cells)
    : width_(width),
      height_(height),
      resolution_m_(resolution_m),
      origin_x_m_(origin_x_m),
      origin_y_m_(origin_y_m),
      cells_(std::move(cells)) {
  MCB_ASSERT(width_ > 0 && height_ > 0 && resolution_m_ > 0.0, "grid must be non-empty");
  MCB_ASSERT(cells_.size() == static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_),
             "cells must hold width * height entries");
  for (std::size_t i = 0; i < cells_.size(); ++i)
    if (cells_[i] == Cell::kFree) free_cells_.push_back(static_cast<std::uint32_t>(i));
}

OccupancyGrid OccupancyGrid::Placed(const Pose2& grid_in_map) const {
  OccupancyGrid g = *this;
  g.grid_in_map_ = grid_in_map;
  g.placed_ = grid_in_map.x_m != 0.0 || grid_in_map.y_m != 0.0 || grid_in_map.heading_rad != 0.0;
  return g;
}

OccupancyGrid::Cell OccupancyGrid::CellAt(int col, int row) const {
  if (col < 0 || col >= width_ || row < 0 || row >= height_) return Cell::kUnknown;
  return cells_[static_cast<std::size_t>(row) * static_cast<std::size_t>(width_) +
                static_cast<std::size_t>(col)];
}

OccupancyGrid::Cell OccupancyGrid::At(double x_m, double y_m) const {
  if (placed_) {
    const Pose2 g = Between(grid_in_map_, Pose2{x_m, y_m, 0.0});
    x_m = g.x_m;
    y_m = g.y_m;
  }
  const double cx = std::floor((x_m - origin_x_m_) / resolution_m_);
  const double cy = std::floor((y_m - origin_y_m_) / resolution_m_);
  if (!(cx >= 0.0 && cx < width_ && cy >= 0.0 && cy < height_)) return Cell::kUnknown;
  return cells_[static_cast<std::size_t>(cy) * static_cast<std::size_t>(width_) +
                static_cast<std::size_t>(cx)];
}

std::pair<double, double> OccupancyGrid::CellCentre(std::uint32_t index) const {
  const auto col = static_cast<int>(index % static_cast<std::uint32_t>(width_));
  const auto row = static_cast<int>(index / static_cast<std::uint32_t>(width_));
  const Pose2 g{origin_x_m_ + (col + 0.5) * resolution_m_, origin_y_m_ + (row + 0.5) * resolution_m_,
                0.0};
  if (!placed_) return {g.x_m, g.y_m};
  const Pose2 m = Compose(grid_in_map_, g);
  return {m.x_m, m.y_m};
}

double OccupancyGrid::free_area_m2() const {
  return static_cast<double>(free_cells_.size()) * resolution_m_ * resolution_m_;
}

std::pair<double, double> OccupancyGrid::SampleFree(Rng& rng) const {
  MCB_ASSERT(!free_cells_.empty(), "SampleFree needs at least one free cell");
  const std::uint32_t index = free_cells_[rng.Below(free_cells_.size())];
  const auto col = static_cast<int>(index % static_cast<std::uint32_t>(width_));
  const auto row = static_cast<int>(index / static_cast<std::uint32_t>(width_));
  // Uniform inside the cell, strictly so that the point maps back to it.
  const double fx = 1e-9 + (1.0 - 2e-9) * rng.Uniform(), fy = 1e-9 + (1.0 - 2e-9) * rng.Uniform();
  const Pose2 g{origin_x_m_ + (col + fx) * resolution_m_, origin_y_m_ + (row + fy) * resolution_m_, 0.0};
  if (!placed_) return {g.x_m, g.y_m};
  const Pose2 m = Compose(grid_in_map_, g);
  return {m.x_m, m.y_m};
}

}  // namespace mcb
