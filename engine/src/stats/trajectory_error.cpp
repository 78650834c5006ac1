// ATE and RPE (trajectory_error.h; Sturm et al. 2012, section VI; alignment: Horn, "Closed-form
// solution of absolute orientation using unit quaternions", JOSA A 1987, reduced to 2-D).
#include "mcb/stats/trajectory_error.h"

#include <cmath>
#include <limits>

#include "mcb/core/input_error.h"
#include "mcb/core/nan.h"

namespace mcb {
namespace {


struct Se2 {
  double x, y, c, s;  // translation, cos and sin of the rotation
};
Se2 Of(const TimedPose2& p) { return {p.x_m, p.y_m, std::cos(p.heading_rad), std::sin(p.heading_rad)}; }
// a^-1 b
Se2 Between(const Se2& a, const Se2& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  return {a.c * dx + a.s * dy, -a.s * dx + a.c * dy, a.c * b.c + a.s * b.s, a.c * b.s - a.s * b.c};
}

}  // namespace

double AbsoluteTrajectoryRmse(std::span<const TimedPose2> truth, std::span<const TimedPose2> estimate) {
  MCB_ASSERT(truth.size() == estimate.size(), "paths must be matched sample by sample");
  const std::size_t n = truth.size();
  if (n < 2) return kNaN;
  double mtx = 0, mty = 0, mex = 0, mey = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mtx += truth[i].x_m; mty += truth[i].y_m; mex += estimate[i].x_m; mey += estimate[i].y_m;
  }
  mtx /= n; mty /= n; mex /= n; mey /= n;
  // The rotation maximising sum t_i . R e_i (centred): angle of sum (e x t, e . t).
  double dot = 0, cross = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ex = estimate[i].x_m - mex, ey = estimate[i].y_m - mey;
    const double tx = truth[i].x_m - mtx, ty = truth[i].y_m - mty;
    dot += ex * tx + ey * ty;
    cross += ex * ty - ey * tx;
  }
  const double a = std::atan2(cross, dot), c = std::cos(a), s = std::sin(a);
  double sq = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ex = estimate[i].x_m - mex, ey = estimate[i].y_m - mey;
    const double rx = c * ex - s * ey + mtx - truth[i].x_m, ry = s * ex + c * ey + mty - truth[i].y_m;
    sq += rx * rx + ry * ry;
  }
  return std::sqrt(sq / n);
}

double RelativePoseRmse(std::span<const TimedPose2> truth, std::span<const TimedPose2> estimate,
                        double delta_s) {
  MCB_ASSERT(truth.size() == estimate.size(), "paths must be matched sample by sample");
  const std::size_t n = truth.size();
  double sq = 0;
  std::size_t pairs = 0, j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (j < i) j = i;
    while (j < n && truth[j].time_s - truth[i].time_s < delta_s) ++j;
    if (j >= n) break;
    const Se2 q = Between(Of(truth[i]), Of(truth[j])), p = Between(Of(estimate[i]), Of(estimate[j]));
    const Se2 e = Between(q, p);
    sq += e.x * e.x + e.y * e.y;
    ++pairs;
  }
  return pairs > 0 ? std::sqrt(sq / static_cast<double>(pairs)) : kNaN;
}

double RelationError(std::span<const TimedPose2> truth, std::span<const TimedPose2> estimate,
                     double max_distance_m) {
  MCB_ASSERT(truth.size() == estimate.size(), "paths must be matched sample by sample");
  const std::size_t n = truth.size();
  double sum = 0;
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (!(std::hypot(truth[j].x_m - truth[i].x_m, truth[j].y_m - truth[i].y_m) <= max_distance_m)) continue;
      const Se2 q = Between(Of(truth[i]), Of(truth[j])), p = Between(Of(estimate[i]), Of(estimate[j]));
      const Se2 e = Between(q, p);
      sum += std::hypot(e.x, e.y);
      ++pairs;
    }
  return pairs > 0 ? sum / static_cast<double>(pairs) : kNaN;
}

}  // namespace mcb
