// The likelihood-field laser model (likelihood_field.h; Thrun, Burgard and Fox 2005, Table 6.3).
#include "mcb/robots/planar/likelihood_field.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <utility>

#include "mcb/stats/distance_transform.h"
#include "robots/planar/simd_kernels.h"

namespace mcb {

namespace {

constexpr double kNoOccupiedCell_m = 1e10;

// One beam over every particle (simd_kernels.h, AddBeamLogLik).
template <bool kFirst>
MCB_KERNEL_INLINE void BeamColumns(const simd::BeamTerms& b, const double* __restrict gx,
                                   const double* __restrict gy, const double* __restrict gc,
                                   const double* __restrict gs, const double* __restrict table,
                                   double* __restrict out, std::size_t n) {
  const double w = b.width, h = b.height;
  const int stride = b.width + 2;  // the padded table has fewer than 2^31 cells (checked when built)
  for (std::size_t i = 0; i < n; ++i) {
    double cx = std::floor(gx[i] + gc[i] * b.lx - gs[i] * b.ly);
    double cy = std::floor(gy[i] + gs[i] * b.lx + gc[i] * b.ly);
    cx = cx >= -1.0 ? (cx <= w ? cx : w) : -1.0;  // NaN: -1
    cy = cy >= -1.0 ? (cy <= h ? cy : h) : -1.0;
    // 32-bit indices: the conversion and the gather vectorise.
    const int k = static_cast<int>(cy + 1.0) * stride + static_cast<int>(cx + 1.0);
    out[i] = (kFirst ? 0.0 : out[i]) + table[k];
  }
}

MCB_KERNEL_INLINE void BeamBody(const simd::BeamTerms& b, const double* gx, const double* gy,
                                const double* gc, const double* gs, const double* table,
                                double* out, bool first, std::size_t n) {
  if (first) {
    BeamColumns<true>(b, gx, gy, gc, gs, table, out, n);
  } else {
    BeamColumns<false>(b, gx, gy, gc, gs, table, out, n);
  }
}

}  // namespace

namespace simd {
void AddBeamLogLikBaseline(const BeamTerms& b, const double* gx, const double* gy, const double* gc,
                           const double* gs, const double* padded_table, double* out, bool first,
                           std::size_t n) {
  BeamBody(b, gx, gy, gc, gs, padded_table, out, first, n);
}
MCB_TARGET_AVX2 void AddBeamLogLikAvx2(const BeamTerms& b, const double* gx, const double* gy,
                                       const double* gc, const double* gs,
                                       const double* padded_table, double* out, bool first,
                                       std::size_t n) {
  BeamBody(b, gx, gy, gc, gs, padded_table, out, first, n);
}
MCB_TARGET_AVX512 void AddBeamLogLikAvx512(const BeamTerms& b, const double* gx, const double* gy,
                                           const double* gc, const double* gs,
                                           const double* padded_table, double* out, bool first,
                                           std::size_t n) {
  BeamBody(b, gx, gy, gc, gs, padded_table, out, first, n);
}
}  // namespace simd

DistanceField::DistanceField(const OccupancyGrid& grid) : geometry_(grid.geometry()) {
  const std::vector<OccupancyGrid::Cell>& cells = grid.cells();
  std::vector<char> occupied(cells.size());
  bool any = false;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    occupied[i] = cells[i] == OccupancyGrid::Cell::kOccupied;
    any = any || occupied[i];
  }
  const std::vector<double> sq = SquaredDistanceTransform(occupied, geometry_.width, geometry_.height);
  distance_m_.resize(sq.size());
  for (std::size_t i = 0; i < sq.size(); ++i)
    distance_m_[i] = any ? std::sqrt(sq[i]) * geometry_.resolution_m : kNoOccupiedCell_m;
}

double DistanceField::At(double x_m, double y_m) const {
  const std::optional<std::size_t> i = geometry_.IndexAt(x_m, y_m);
  return i ? distance_m_[*i] : -1.0;
}

LikelihoodField::LikelihoodField(std::shared_ptr<const DistanceField> field,
                                 const LikelihoodFieldParams& params, double max_range_m)
    : field_(std::move(field)), params_(params), max_range_m_(max_range_m) {
  MCB_ASSERT(field_ != nullptr && params_.sigma_hit_m > 0.0 && max_range_m_ > 0.0 &&
                 params_.z_hit >= 0.0 && params_.z_rand >= 0.0 &&
                 params_.z_hit + params_.z_rand > 0.0 && params_.max_beams >= 1,
             "likelihood field parameters must be valid");
  outside_ = LogLikelihoodOfDistance(-1.0);
  const int w = field_->geometry().width, h = field_->geometry().height;
  const auto stride = static_cast<std::size_t>(w) + 2;
  padded_.assign(stride * (static_cast<std::size_t>(h) + 2), outside_);
  MCB_ASSERT(padded_.size() < (std::size_t{1} << 31), "the likelihood field's table must have < 2^31 cells");
  const std::span<const double> d = field_->distances_m();
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      padded_[static_cast<std::size_t>(r + 1) * stride + static_cast<std::size_t>(c + 1)] =
          LogLikelihoodOfDistance(d[static_cast<std::size_t>(r) * static_cast<std::size_t>(w) +
                                    static_cast<std::size_t>(c)]);
}

double LikelihoodField::LogLikelihoodOfDistance(double d_m) const {
  const double s = params_.sigma_hit_m;
  const double rand = params_.z_rand / max_range_m_;
  if (d_m < 0.0) return std::log(rand);  // -inf when z_rand = 0: outside the map is impossible
  const double hit = params_.z_hit * std::exp(-0.5 * d_m * d_m / (s * s)) /
                     (s * std::sqrt(2.0 * std::numbers::pi));
  return std::log(hit + rand);
}

double LikelihoodField::LogLikelihoodAt(double x_m, double y_m) const {
  return LogLikelihoodOfDistance(field_->At(x_m, y_m));
}

std::vector<int> SubsampledBeams(int n, int m) {
  std::vector<int> used;
  if (m >= n || m == 1) {
    const int count = std::min(m, n);
    for (int k = 0; k < count; ++k) used.push_back(k);
    return used;
  }
  const int step = (n - 1) / (m - 1);
  for (int k = 0; k < n && static_cast<int>(used.size()) < m; k += step) used.push_back(k);
  return used;
}

std::vector<int> LikelihoodField::BeamsUsed(int n) const { return SubsampledBeams(n, params_.max_beams); }

int LikelihoodField::WeighScan(const LaserScanView& scan, const Eigen::ArrayXd& hc,
                               const Eigen::ArrayXd& hs, PlanarParticles& p,
                               Eigen::ArrayXd& step_loglik, bool first, LaserScratch& s) const {
  const Eigen::Index n = p.size();
  const auto beams = static_cast<int>(scan.angles_rad.size());
  const int m = params_.max_beams;
  const int step = m >= beams || m == 1 ? 1 : (beams - 1) / (m - 1);
  const int count = std::min(m, beams);
  // The particles in the grid frame, in cells from its origin.
  const GridGeometry& geo = field_->geometry();
  const Pose2& g = geo.grid_in_map;
  const double cg = std::cos(g.heading_rad), sg = std::sin(g.heading_rad);
  const double inv_res = 1.0 / geo.resolution_m;
  const double ox = geo.origin_x_m, oy = geo.origin_y_m;
  s.gx.resize(n);
  s.gy.resize(n);
  s.gc.resize(n);
  s.gs.resize(n);
  s.scan_loglik.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double dx = p.x_m[i] - g.x_m, dy = p.y_m[i] - g.y_m;
    s.gx[i] = (cg * dx + sg * dy - ox) * inv_res;
    s.gy[i] = (-sg * dx + cg * dy - oy) * inv_res;
    s.gc[i] = hc[i] * cg + hs[i] * sg;  // cos(h - grid heading)
    s.gs[i] = hs[i] * cg - hc[i] * sg;
  }
  simd::BeamTerms terms;
  terms.width = geo.width;
  terms.height = geo.height;
  int weighed = 0;
  for (int used = 0, k = 0; used < count && k < beams; ++used, k += step) {
    const double r = scan.ranges[k];
    if (!(r < scan.max_range_m) || !(r >= 0.0)) continue;  // no return (or not a reading)
    const double a = scan.angles_rad[static_cast<std::size_t>(k)];
    terms.lx = r * std::cos(a) * inv_res;
    terms.ly = r * std::sin(a) * inv_res;
    simd::Dispatch(simd::AddBeamLogLikBaseline, simd::AddBeamLogLikAvx2,
                   simd::AddBeamLogLikAvx512, terms, s.gx.data(), s.gy.data(), s.gc.data(),
                   s.gs.data(), padded_.data(), s.scan_loglik.data(), weighed == 0,
                   static_cast<std::size_t>(n));
    ++weighed;
  }
  if (weighed == 0) return 0;
  p.log_weight += s.scan_loglik;
  if (first) {
    step_loglik = s.scan_loglik;
  } else {
    step_loglik += s.scan_loglik;
  }
  return weighed;
}

}  // namespace mcb
