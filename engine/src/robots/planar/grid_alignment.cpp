// Grid-to-path registration by generalized Hough voting over translations per rotation (Ballard,
// "Generalizing the Hough transform to detect arbitrary shapes", 1981), then a local grid search.
#include "mcb/robots/planar/grid_alignment.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mcb {
namespace {

struct Point {
  double x, y;
};

constexpr double kOccupiedPenalty = 3.0;  // a path point on a wall costs three free points

// Fraction of points on free cells; with `penalised`, minus kOccupiedPenalty per occupied point.
double FreeFraction(const OccupancyGrid& grid, const std::vector<Point>& pts, const Pose2& map_in_grid,
                    bool penalised = false) {
  if (pts.empty()) return 0.0;
  std::size_t occupied = 0;
  const double c = std::cos(map_in_grid.heading_rad), s = std::sin(map_in_grid.heading_rad);
  std::size_t free = 0;
  const double res = grid.resolution_m();
  for (const Point& p : pts) {
    const double gx = map_in_grid.x_m + c * p.x - s * p.y;
    const double gy = map_in_grid.y_m + s * p.x + c * p.y;
    const int col = static_cast<int>(std::floor((gx - grid.origin_x_m()) / res));
    const int row = static_cast<int>(std::floor((gy - grid.origin_y_m()) / res));
    const OccupancyGrid::Cell cell = grid.CellAt(col, row);
    free += cell == OccupancyGrid::Cell::kFree;
    occupied += cell == OccupancyGrid::Cell::kOccupied;
  }
  const double penalty = penalised ? kOccupiedPenalty * static_cast<double>(occupied) : 0.0;
  return (static_cast<double>(free) - penalty) / static_cast<double>(pts.size());
}

}  // namespace

GridAlignment AlignGridToPath(const OccupancyGrid& grid, const PlanarRun& run,
                              const GridAlignmentOptions& o) {
  GridAlignment out;
  std::vector<Point> all, pts;
  for (const auto& s : run.steps) {
    if (!s.reference_valid) continue;
    all.push_back({s.reference.x_m, s.reference.y_m});
    if (pts.empty() || std::hypot(s.reference.x_m - pts.back().x, s.reference.y_m - pts.back().y) >=
                           o.point_spacing_m)
      pts.push_back(all.back());
  }
  out.points = pts.size();
  if (pts.size() < 10) {
    out.free_fraction = FreeFraction(grid, all, Inverse(grid.grid_in_map()));
    return out;
  }
  double cx = 0.0, cy = 0.0;
  for (const Point& p : pts) { cx += p.x; cy += p.y; }
  cx /= static_cast<double>(pts.size());
  cy /= static_cast<double>(pts.size());
  // Coarse free cells (majority of the fine cells free), in grid-frame metres.
  const int f = std::max(1, static_cast<int>(std::lround(o.coarse_cell_m / grid.resolution_m())));
  const double cell = f * grid.resolution_m();
  // Coarse cells vote +1 when most of their fine cells are free, -kOccupiedPenalty when any is
  // occupied.
  std::vector<Point> coarse_free, coarse_occupied;
  for (int row = 0; row + f <= grid.height(); row += f) {
    for (int col = 0; col + f <= grid.width(); col += f) {
      int n = 0, occ = 0;
      for (int r = 0; r < f; ++r)
        for (int c = 0; c < f; ++c) {
          const OccupancyGrid::Cell cl = grid.CellAt(col + c, row + r);
          n += cl == OccupancyGrid::Cell::kFree;
          occ += cl == OccupancyGrid::Cell::kOccupied;
        }
      const Point centre{grid.origin_x_m() + (col + 0.5 * f) * grid.resolution_m(),
                         grid.origin_y_m() + (row + 0.5 * f) * grid.resolution_m()};
      if (occ > 0) coarse_occupied.push_back(centre);
      else if (2 * n > f * f) coarse_free.push_back(centre);
    }
  }
  // Translation accumulator covering grid extent +- path extent.
  double ext = 0.0;
  for (const Point& p : pts) ext = std::max(ext, std::hypot(p.x - cx, p.y - cy));
  const double x0 = grid.origin_x_m() - ext, y0 = grid.origin_y_m() - ext;
  const int nx = static_cast<int>(std::ceil((grid.width() * grid.resolution_m() + 2 * ext) / cell)) + 1;
  const int ny = static_cast<int>(std::ceil((grid.height() * grid.resolution_m() + 2 * ext) / cell)) + 1;
  std::vector<std::int32_t> acc(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  const int n_heading = static_cast<int>(std::ceil(2.0 * std::numbers::pi / o.coarse_heading_rad));
  std::vector<double> best_score(static_cast<std::size_t>(n_heading), 0.0);
  std::vector<Point> best_t(static_cast<std::size_t>(n_heading));
  std::vector<Point> q(pts.size());
  for (int h = 0; h < n_heading; ++h) {
    const double th = h * o.coarse_heading_rad;
    const double c = std::cos(th), s = std::sin(th);
    for (std::size_t i = 0; i < pts.size(); ++i)
      q[i] = {c * (pts[i].x - cx) - s * (pts[i].y - cy), s * (pts[i].x - cx) + c * (pts[i].y - cy)};
    std::fill(acc.begin(), acc.end(), 0);
    auto vote = [&](const std::vector<Point>& cells, std::int32_t weight) {
      for (const Point& g : cells) {
        for (const Point& p : q) {
          const int ix = static_cast<int>((g.x - p.x - x0) / cell);
          const int iy = static_cast<int>((g.y - p.y - y0) / cell);
          if (ix < 0 || iy < 0 || ix >= nx || iy >= ny) continue;
          acc[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(ix)] += weight;
        }
      }
    };
    vote(coarse_free, 1);
    vote(coarse_occupied, -static_cast<std::int32_t>(kOccupiedPenalty));
    const auto top_it = std::max_element(acc.begin(), acc.end());
    const std::int32_t top = *top_it;
    const auto top_i = static_cast<std::size_t>(top_it - acc.begin());
    best_score[static_cast<std::size_t>(h)] = static_cast<double>(top) / static_cast<double>(pts.size());
    best_t[static_cast<std::size_t>(h)] = {x0 + (static_cast<double>(top_i % static_cast<std::size_t>(nx)) + 0.5) * cell,
                                           y0 + (static_cast<double>(top_i / static_cast<std::size_t>(nx)) + 0.5) * cell};
  }
  const auto h_best = static_cast<int>(std::max_element(best_score.begin(), best_score.end()) - best_score.begin());
  out.coarse_score = best_score[static_cast<std::size_t>(h_best)];
  for (int h = 0; h < n_heading; ++h) {
    const double d = std::abs(std::remainder((h - h_best) * o.coarse_heading_rad, 2.0 * std::numbers::pi));
    if (d > 20.0 * std::numbers::pi / 180.0)
      out.runner_up_fraction = std::max(out.runner_up_fraction, best_score[static_cast<std::size_t>(h)]);
  }
  // map_in_grid: g = t + R(th) (p - c)  =>  translation t - R(th) c, heading th.
  auto to_pose = [&](double th, double tx, double ty) {
    const double c = std::cos(th), s = std::sin(th);
    return Pose2{tx - (c * cx - s * cy), ty - (s * cx + c * cy), WrapAngle(th)};
  };
  double th = h_best * o.coarse_heading_rad;
  double tx = best_t[static_cast<std::size_t>(h_best)].x, ty = best_t[static_cast<std::size_t>(h_best)].y;
  double best = FreeFraction(grid, all, to_pose(th, tx, ty), true);
  // Local refinement: shrinking pattern search over (th, tx, ty) on the fine grid.
  double step_t = cell, step_h = o.coarse_heading_rad;
  while (step_t > 0.2 * grid.resolution_m()) {
    bool improved = true;
    while (improved) {
      improved = false;
      for (int dh = -1; dh <= 1; ++dh)
        for (int dx = -1; dx <= 1; ++dx)
          for (int dy = -1; dy <= 1; ++dy) {
            if (dh == 0 && dx == 0 && dy == 0) continue;
            const double score = FreeFraction(grid, all, to_pose(th + dh * step_h, tx + dx * step_t, ty + dy * step_t), true);
            if (score > best + 1e-12) {
              best = score;
              th += dh * step_h;
              tx += dx * step_t;
              ty += dy * step_t;
              improved = true;
            }
          }
    }
    step_t *= 0.5;
    step_h *= 0.5;
  }
  out.grid_in_map = Inverse(to_pose(th, tx, ty));
  out.free_fraction = FreeFraction(grid, all, to_pose(th, tx, ty));
  return out;
}

}  // namespace mcb
