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
  MCB_ASSERT(params_.sigma_m > 0.0 && params_.kernel_cells >= 1 && params_.truncation_sigmas > 0.0 &&
                 params_.match_beams >= 1 && params_.likelihood_gain > 0.0 && max_range_m_ > 0.0,
             "scan matcher parameters must be valid");
  beams_ = SubsampledBeams(static_cast<int>(angles.size()), params_.match_beams);
  for (int k : beams_) {
    cos_a_.push_back(std::cos(angles[static_cast<std::size_t>(k)]));
    sin_a_.push_back(std::sin(angles[static_cast<std::size_t>(k)]));
  }
}

namespace {

// Squared distance (cells^2) from point (ex, ey) to the surface of occupied cell (col, row): the
// sides it shares with free cells (log odds < 0); infinity when it has none.
double SquaredDistanceToSurface(const TiledLogOddsMap& map, int col, int row, double ex,
                                double ey) {
  double d2 = std::numeric_limits<double>::infinity();
  auto side = [&](double x0, double y0, bool vertical) {  // the unit side from (x0, y0)
    const double qx = vertical ? x0 : std::clamp(ex, x0, x0 + 1.0);
    const double qy = vertical ? std::clamp(ey, y0, y0 + 1.0) : y0;
    d2 = std::min(d2, (ex - qx) * (ex - qx) + (ey - qy) * (ey - qy));
  };
  if (map.LogOdds(col - 1, row) < 0.0F) side(col, row, true);
  if (map.LogOdds(col + 1, row) < 0.0F) side(col + 1, row, true);
  if (map.LogOdds(col, row - 1) < 0.0F) side(col, row, false);
  if (map.LogOdds(col, row + 1) < 0.0F) side(col, row + 1, false);
  return d2;
}

}  // namespace

ScanScore ScanMatcher::Score(const TiledLogOddsMap& map, const Pose2& pose,
                             std::span<const double> ranges) const {
  const GridGeometry& g = map.geometry();
  const Pose2 p = g.PoseInCells(pose);
  const double ch = std::cos(p.heading_rad), sh = std::sin(p.heading_rad);
  const double inv_res = 1.0 / g.resolution_m;
  const int kc = params_.kernel_cells;
  // In cells^2: -d^2 res^2 / (2 sigma^2).
  const double scale = -0.5 * g.resolution_m * g.resolution_m / (params_.sigma_m * params_.sigma_m);
  // The truncation: every point within kc cells of the end point lies in its window.
  const double reach =
      std::min(static_cast<double>(kc), params_.truncation_sigmas * params_.sigma_m * inv_res);
  const double reach2 = reach * reach;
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
      for (int dc = -kc; dc <= kc; ++dc)
        if (map.LogOdds(col + dc, row + dr) > 0.0F)
          best = std::min(best, SquaredDistanceToSurface(map, col + dc, row + dr, ex, ey));
    s.matched += best < std::numeric_limits<double>::infinity();
    sum += scale * std::min(best, reach2);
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
