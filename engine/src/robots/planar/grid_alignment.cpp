// Grid-to-path registration by generalized Hough voting over translations per rotation (Ballard,
// "Generalizing the Hough transform to detect arbitrary shapes", 1981), then a local grid search.
#include "mcb/robots/planar/grid_alignment.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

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
  for (const Point& p : pts) {
    const double gx = map_in_grid.x_m + c * p.x - s * p.y;
    const double gy = map_in_grid.y_m + s * p.x + c * p.y;
    const std::optional<std::size_t> i = grid.geometry().IndexAtGridPoint(gx, gy);
    const OccupancyGrid::Cell cell = i ? grid.cells()[*i] : OccupancyGrid::Cell::kUnknown;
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
  // Coarse cells (f x f fine cells) vote +1 when most of their fine cells are free,
  // -kOccupiedPenalty when any is occupied: the weight image w (nr x nc, row-major), with each
  // row's span of non-zero columns. Cell centres in grid-frame metres.
  const int f = std::max(1, static_cast<int>(std::lround(o.coarse_cell_m / grid.resolution_m())));
  const double cell = f * grid.resolution_m();
  const int nr = grid.height() / f, nc = grid.width() / f;
  std::vector<std::int32_t> w(static_cast<std::size_t>(nr) * static_cast<std::size_t>(nc), 0);
  std::vector<int> span_lo(static_cast<std::size_t>(nr), nc), span_hi(static_cast<std::size_t>(nr), -1);
  std::vector<double> centre_x(static_cast<std::size_t>(nc)), centre_y(static_cast<std::size_t>(nr));
  for (int c = 0; c < nc; ++c)
    centre_x[static_cast<std::size_t>(c)] = grid.origin_x_m() + (c * f + 0.5 * f) * grid.resolution_m();
  for (int r = 0; r < nr; ++r)
    centre_y[static_cast<std::size_t>(r)] = grid.origin_y_m() + (r * f + 0.5 * f) * grid.resolution_m();
  for (int r = 0; r < nr; ++r) {
    for (int c = 0; c < nc; ++c) {
      int n = 0, occ = 0;
      for (int dr = 0; dr < f; ++dr)
        for (int dc = 0; dc < f; ++dc) {
          const OccupancyGrid::Cell cl = grid.CellAt(c * f + dc, r * f + dr);
          n += cl == OccupancyGrid::Cell::kFree;
          occ += cl == OccupancyGrid::Cell::kOccupied;
        }
      const std::int32_t v = occ > 0 ? -static_cast<std::int32_t>(kOccupiedPenalty) : 2 * n > f * f ? 1 : 0;
      if (v == 0) continue;
      w[static_cast<std::size_t>(r) * static_cast<std::size_t>(nc) + static_cast<std::size_t>(c)] = v;
      span_lo[static_cast<std::size_t>(r)] = std::min(span_lo[static_cast<std::size_t>(r)], c);
      span_hi[static_cast<std::size_t>(r)] = std::max(span_hi[static_cast<std::size_t>(r)], c);
    }
  }
  // Translation accumulator covering grid extent +- path extent.
  double ext = 0.0;
  for (const Point& p : pts) ext = std::max(ext, std::hypot(p.x - cx, p.y - cy));
  const double x0 = grid.origin_x_m() - ext, y0 = grid.origin_y_m() - ext;
  const int nx = static_cast<int>(std::ceil((grid.width() * grid.resolution_m() + 2 * ext) / cell)) + 1;
  const int ny = static_cast<int>(std::ceil((grid.height() * grid.resolution_m() + 2 * ext) / cell)) + 1;
  const int n_heading = static_cast<int>(std::ceil(2.0 * std::numbers::pi / o.coarse_heading_rad));
  std::vector<double> best_score(static_cast<std::size_t>(n_heading), 0.0);
  std::vector<Point> best_t(static_cast<std::size_t>(n_heading));
  // Headings are independent: in parallel chunks, each with its own accumulator, each writing
  // only its headings' best (the same numbers on any thread count).
  tbb::parallel_for(tbb::blocked_range<int>(0, n_heading, 8),
                    [&](const tbb::blocked_range<int>& range) {
    std::vector<std::int32_t> acc(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
    std::vector<Point> q(pts.size());
    std::vector<int> bin_x(static_cast<std::size_t>(nc));
    for (int h = range.begin(); h < range.end(); ++h) {
      const double th = h * o.coarse_heading_rad;
      const double c = std::cos(th), s = std::sin(th);
      for (std::size_t i = 0; i < pts.size(); ++i)
        q[i] = {c * (pts[i].x - cx) - s * (pts[i].y - cy), s * (pts[i].x - cx) + c * (pts[i].y - cy)};
      std::fill(acc.begin(), acc.end(), 0);
      // Cell g votes for point p at bin ((g.x - p.x - x0) / cell, (g.y - p.y - y0) / cell),
      // truncated; bins outside the accumulator are dropped. The bins of a point depend on the
      // column and the row separately: per point, the column bins are tabled, and where they are
      // the column plus one offset (nearly always) a row's votes are one contiguous add.
      for (const Point& p : q) {
        int lo = nc, hi = -1;
        for (int col = 0; col < nc; ++col) {
          const int ix = static_cast<int>((centre_x[static_cast<std::size_t>(col)] - p.x - x0) / cell);
          bin_x[static_cast<std::size_t>(col)] = ix;
          if (ix < 0 || ix >= nx) continue;
          lo = std::min(lo, col);
          hi = std::max(hi, col);
        }
        if (hi < 0) continue;
        bool shifted = true;  // bin_x[col] == col + offset on [lo, hi] (in range there: monotone)
        const int offset = bin_x[static_cast<std::size_t>(lo)] - lo;
        for (int col = lo; col <= hi; ++col) shifted = shifted && bin_x[static_cast<std::size_t>(col)] == col + offset;
        for (int row = 0; row < nr; ++row) {
          const int iy = static_cast<int>((centre_y[static_cast<std::size_t>(row)] - p.y - y0) / cell);
          if (iy < 0 || iy >= ny) continue;
          const int a = std::max(lo, span_lo[static_cast<std::size_t>(row)]);
          const int b = std::min(hi, span_hi[static_cast<std::size_t>(row)]);
          if (a > b) continue;
          const std::int32_t* src = w.data() + static_cast<std::size_t>(row) * static_cast<std::size_t>(nc);
          std::int32_t* dst = acc.data() + static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx);
          if (shifted) {
            std::int32_t* d = dst + (a + offset);
            const std::int32_t* v = src + a;
            for (int k = 0; k <= b - a; ++k) d[k] += v[k];
          } else {
            for (int col = a; col <= b; ++col) dst[bin_x[static_cast<std::size_t>(col)]] += src[col];
          }
        }
      }
      const auto top_it = std::max_element(acc.begin(), acc.end());
      const std::int32_t top = *top_it;
      const auto top_i = static_cast<std::size_t>(top_it - acc.begin());
      best_score[static_cast<std::size_t>(h)] = static_cast<double>(top) / static_cast<double>(pts.size());
      best_t[static_cast<std::size_t>(h)] = {x0 + (static_cast<double>(top_i % static_cast<std::size_t>(nx)) + 0.5) * cell,
                                             y0 + (static_cast<double>(top_i / static_cast<std::size_t>(nx)) + 0.5) * cell};
    }
  });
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
