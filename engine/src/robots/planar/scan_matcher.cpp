// Scan matching and the improved proposal (scan_matcher.h; Grisetti, Stachniss and Burgard 2007,
// section IV, eqs. 9-12; gmapping's ScanMatcher::optimize and likelihoodAndScore).
#include "mcb/robots/planar/scan_matcher.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "mcb/core/input_error.h"
#include "mcb/robots/planar/likelihood_field.h"

namespace mcb {

ScanMatcher::ScanMatcher(const ScanMatchParams& params, std::span<const double> angles,
                         double max_range_m)
    : params_(params), max_range_m_(max_range_m) {
  MCB_ASSERT(params_.sigma_m > 0.0 && params_.kernel_cells >= 0 && params_.match_beams >= 1 &&
                 params_.likelihood_gain > 0.0 && max_range_m_ > 0.0,
             "scan matcher parameters must be valid");
  beams_ = SubsampledBeams(static_cast<int>(angles.size()), params_.match_beams);
  for (int k : beams_) {
    cos_a_.push_back(std::cos(angles[static_cast<std::size_t>(k)]));
    sin_a_.push_back(std::sin(angles[static_cast<std::size_t>(k)]));
  }
}

ScanScore ScanMatcher::Score(const TiledLogOddsMap& map, const Pose2& pose,
                             std::span<const double> ranges) const {
  const GridGeometry& g = map.geometry();
  const Pose2 p = g.PoseInCells(pose);
  const double ch = std::cos(p.heading_rad), sh = std::sin(p.heading_rad);
  const double inv_res = 1.0 / g.resolution_m;
  const int kc = params_.kernel_cells;
  // In cells^2: -d^2 res^2 / (2 sigma^2).
  const double scale = -0.5 * g.resolution_m * g.resolution_m / (params_.sigma_m * params_.sigma_m);
  // No cell in the kernel: the value beyond its farthest reach (a mean end point lies inside
  // its cell, so within the kernel d < sqrt(2) (kc + 1) cells).
  const double miss = scale * 2.0 * (kc + 1.0) * (kc + 1.0);
  ScanScore s;
  double sum = 0.0;
  for (std::size_t b = 0; b < beams_.size(); ++b) {
    const double r = ranges[static_cast<std::size_t>(beams_[b])];
    if (!(r < max_range_m_) || !(r >= 0.0)) continue;
    ++s.used;
    const double rc = r * inv_res;
    const double ex = p.x_m + rc * (ch * cos_a_[b] - sh * sin_a_[b]);
    const double ey = p.y_m + rc * (sh * cos_a_[b] + ch * sin_a_[b]);
    const int col = static_cast<int>(std::floor(ex)), row = static_cast<int>(std::floor(ey));
    double best = std::numeric_limits<double>::infinity();
    for (int dr = -kc; dr <= kc; ++dr)
      for (int dc = -kc; dc <= kc; ++dc) {
        const TiledLogOddsMap::Cell* c = map.CellAt(col + dc, row + dr);
        if (c == nullptr || !(c->log_odds > 0.0F) || c->hits == 0) continue;
        const double ux = ex - c->hit_x, uy = ey - c->hit_y;
        best = std::min(best, ux * ux + uy * uy);
      }
    if (best < std::numeric_limits<double>::infinity()) {
      ++s.matched;
      sum += scale * best;
    } else {
      sum += miss;
    }
  }
  s.log_likelihood = sum / params_.likelihood_gain;
  return s;
}

ScanProposal ScanMatcher::FromSamples(const Pose2& match, const double* log_q, const Pose2* points) const {
  constexpr int kK = 27;
  const double top = *std::max_element(log_q, log_q + kK);
  ScanProposal out;
  if (!std::isfinite(top)) {  // nothing to weigh by: the match itself, weight factor 0
    out.mean = match;
    out.log_eta = -std::numeric_limits<double>::infinity();
    return out;
  }
  double w[kK], sum = 0.0;
  for (int j = 0; j < kK; ++j) sum += w[j] = std::exp(log_q[j] - top);
  Eigen::Vector3d mu = Eigen::Vector3d::Zero();
  auto offset = [&](int j) {  // relative to the match, heading along the shorter arc
    return Eigen::Vector3d(points[j].x_m - match.x_m, points[j].y_m - match.y_m,
                           AngleDiff(points[j].heading_rad, match.heading_rad));
  };
  for (int j = 0; j < kK; ++j) mu += (w[j] / sum) * offset(j);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int j = 0; j < kK; ++j) {
    const Eigen::Vector3d d = offset(j) - mu;
    cov += (w[j] / sum) * d * d.transpose();
  }
  out.mean = {match.x_m + mu[0], match.y_m + mu[1], WrapAngle(match.heading_rad + mu[2])};
  out.covariance = cov;
  out.log_eta = top + std::log(sum);
  return out;
}

Pose2 ScanMatcher::Sample(const ScanProposal& q, Rng& rng) {
  // Cholesky of the (positive semi-definite) covariance, with a tiny diagonal for the degenerate
  // case where one point holds all the weight.
  const Eigen::LLT<Eigen::Matrix3d> llt(q.covariance + 1e-12 * Eigen::Matrix3d::Identity());
  const double n0 = rng.Normal(), n1 = rng.Normal(), n2 = rng.Normal();
  const Eigen::Vector3d d = llt.matrixL() * Eigen::Vector3d(n0, n1, n2);
  return {q.mean.x_m + d[0], q.mean.y_m + d[1], WrapAngle(q.mean.heading_rad + d[2])};
}

}  // namespace mcb
