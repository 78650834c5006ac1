// ATE and RPE (trajectory_error.h; Sturm et al. 2012, section VI; alignment: Horn, "Closed-form
// solution of absolute orientation using unit quaternions", JOSA A 1987, reduced to 2-D).
#include "mcb/stats/trajectory_error.h"

#include <cmath>
#include <limits>
#include <numbers>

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

TimedPose2 RigidAlignment2::Apply(const TimedPose2& p) const {
  const double c = std::cos(rotation_rad), s = std::sin(rotation_rad);
  const double ex = p.x_m - estimate_mean_x_m, ey = p.y_m - estimate_mean_y_m;
  return {p.time_s, c * ex - s * ey + truth_mean_x_m, s * ex + c * ey + truth_mean_y_m,
          std::remainder(p.heading_rad + rotation_rad, 2.0 * std::numbers::pi)};
}

RigidAlignment2 AlignTrajectory(std::span<const TimedPose2> truth, std::span<const TimedPose2> estimate) {
  MCB_ASSERT(truth.size() == estimate.size(), "paths must be matched sample by sample");
  const std::size_t n = truth.size();
  RigidAlignment2 r;
  if (n < 2) return r;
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
  r.rotation_rad = std::atan2(cross, dot);
  r.estimate_mean_x_m = mex;
  r.estimate_mean_y_m = mey;
  r.truth_mean_x_m = mtx;
  r.truth_mean_y_m = mty;
  return r;
}

double AbsoluteTrajectoryRmse(std::span<const TimedPose2> truth, std::span<const TimedPose2> estimate) {
  const std::size_t n = truth.size();
  if (n < 2) return kNaN;
  const RigidAlignment2 al = AlignTrajectory(truth, estimate);
  double sq = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const TimedPose2 e = al.Apply(estimate[i]);
    const double rx = e.x_m - truth[i].x_m, ry = e.y_m - truth[i].y_m;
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
