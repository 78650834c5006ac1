#pragma once
// Exact traversal of the cells a ray crosses on a regular 2-D grid (Amanatides and Woo, "A fast
// voxel traversal algorithm for ray tracing", Eurographics 1987): every cell whose interior the
// ray enters is visited once, in order, with the distances at which the ray enters and leaves
// it. No allocation; header-only so that the visitor inlines into the laser's and the mapper's
// loops.
//
// Units: the ray starts at (x, y) in GRID units (cell (c, r) covers [c, c + 1) x [r, r + 1)),
// with unit direction (dx, dy) and length max_t, also in cells. Cells outside [0, width) x
// [0, height) end the walk (a ray starting outside visits nothing). Ties (the ray passing exactly
// through a cell corner) step in x first, so the walk is the same on every run.
#include <cmath>
#include <limits>

namespace mcb {

// visit(col, row, t_enter, t_exit) -> bool: false stops the walk. Returns the distance reached
// (max_t, the exit of the last visited cell or where a visitor stopped the walk, in cells).
template <class Visit>
double TraverseGrid(double x, double y, double dx, double dy, double max_t, int width, int height,
                    Visit&& visit) {
  int col = static_cast<int>(std::floor(x)), row = static_cast<int>(std::floor(y));
  if (col < 0 || row < 0 || col >= width || row >= height || !(max_t > 0.0)) return 0.0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int step_c = dx > 0.0 ? 1 : -1, step_r = dy > 0.0 ? 1 : -1;
  // tMax: distance along the ray to the next vertical / horizontal cell boundary; tDelta: the
  // distance between two such boundaries (Amanatides and Woo, section 3).
  const double delta_c = dx != 0.0 ? 1.0 / std::abs(dx) : kInf;
  const double delta_r = dy != 0.0 ? 1.0 / std::abs(dy) : kInf;
  double max_c = dx > 0.0 ? (col + 1 - x) * delta_c : dx < 0.0 ? (x - col) * delta_c : kInf;
  double max_r = dy > 0.0 ? (row + 1 - y) * delta_r : dy < 0.0 ? (y - row) * delta_r : kInf;
  double t = 0.0;
  for (;;) {
    const double t_exit = std::min(std::min(max_c, max_r), max_t);
    if (!visit(col, row, t, t_exit)) return t_exit;
    if (t_exit >= max_t) return max_t;
    t = t_exit;
    if (max_c <= max_r) {
      col += step_c;
      max_c += delta_c;
      if (col < 0 || col >= width) return t;
    } else {
      row += step_r;
      max_r += delta_r;
      if (row < 0 || row >= height) return t;
    }
  }
}

}  // namespace mcb
