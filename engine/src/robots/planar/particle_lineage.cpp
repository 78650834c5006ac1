// Lagged ancestral families and the Monte Carlo covariance of the weighted mean (Chan and Lai
// 2013; Olsson and Douc 2019).
#include "mcb/robots/planar/particle_lineage.h"

#include <algorithm>
#include <atomic>

#include "robots/planar/particle_blocks.h"
#include "mcb/core/angle.h"
#include "mcb/core/input_error.h"

namespace mcb {

void ParticleLineage::Configure(int lag, Eigen::Index max_particles) {
  MCB_ASSERT(lag >= 1 && max_particles >= 1, "a lineage needs a lag and particles");
  lag_ = lag;
  max_ = max_particles;
  labels_.assign(static_cast<std::size_t>(lag_ * max_), 0);
  scratch_.assign(labels_.size(), 0);
  sums_.assign(static_cast<std::size_t>(6 * max_), 0.0);
  Reset(max_particles);
}

void ParticleLineage::Reset(Eigen::Index n) {
  MCB_ASSERT(n <= max_, "more particles than the lineage was configured for");
  n_ = n;
  for (int l = 0; l < lag_; ++l)
    for (Eigen::Index i = 0; i < n; ++i)
      labels_[static_cast<std::size_t>(l * max_ + i)] = static_cast<int>(i);
}

void ParticleLineage::Resampled(const std::vector<int>& ancestors) {
  const auto n = static_cast<Eigen::Index>(ancestors.size());
  MCB_ASSERT(n <= max_, "more particles than the lineage was configured for");
  auto copy = [&](Eigen::Index begin, Eigen::Index end) {
    for (Eigen::Index k = begin; k < end; ++k) {
      const int a = ancestors[static_cast<std::size_t>(k)];
      scratch_[static_cast<std::size_t>(k)] = a;  // one resampling back: the parent itself
      for (int l = 1; l < lag_; ++l)
        scratch_[static_cast<std::size_t>(l * max_ + k)] =
            labels_[static_cast<std::size_t>((l - 1) * max_ + a)];
    }
  };
  if (UsesParticleBlocks(n)) {  // elementwise: the same in blocks, in parallel
    ForEachParticleBlock(n, [&](Eigen::Index, Eigen::Index begin, Eigen::Index end) {
      copy(begin, end);
    });
  } else {
    copy(0, n);
  }
  labels_.swap(scratch_);
  n_ = n;
}

void ParticleLineage::Replaced(Eigen::Index i) {
  const int label = static_cast<int>(max_ + fresh_);
  fresh_ = (fresh_ + 1) % max_;
  for (int l = 0; l < lag_; ++l) labels_[static_cast<std::size_t>(l * max_ + i)] = label;
}

Eigen::Matrix3d ParticleLineage::MeanCovariance(const Eigen::ArrayXd& weight,
                                                const PlanarParticles& particles,
                                                const Pose2& mean) {
  MCB_ASSERT(particles.size() == n_ && weight.size() == n_,
             "the lineage and the particle set disagree on the set's size");
  const int* family = labels_.data() + static_cast<std::size_t>((lag_ - 1) * max_);
  bool sorted = true;
  if (UsesParticleBlocks(n_)) {  // in blocks, each with the last label of the block before
    std::atomic<bool> unsorted{false};
    ForEachParticleBlock(n_, [&](Eigen::Index, Eigen::Index begin, Eigen::Index end) {
      if (!std::is_sorted(family + (begin > 0 ? begin - 1 : 0), family + end))
        unsorted.store(true, std::memory_order_relaxed);
    });
    sorted = !unsorted.load();
  } else {
    sorted = std::is_sorted(family, family + n_);
  }
  if (sorted) return RunsCovariance(family, weight, particles, mean);
  for (Eigen::Index i = 0; i < n_; ++i) {
    double* s = sums_.data() + 3 * static_cast<std::size_t>(family[i]);
    const double w = weight[i];
    s[0] += w * (particles.x_m[i] - mean.x_m);
    s[1] += w * (particles.y_m[i] - mean.y_m);
    s[2] += w * AngleDiff(particles.heading_rad[i], mean.heading_rad);
  }
  Eigen::Matrix3d v = Eigen::Matrix3d::Zero();
  for (Eigen::Index i = 0; i < n_; ++i) {
    double* s = sums_.data() + 3 * static_cast<std::size_t>(family[i]);
    if (s[0] == 0.0 && s[1] == 0.0 && s[2] == 0.0) continue;  // counted (or nothing to count)
    const Eigen::Vector3d f(s[0], s[1], s[2]);
    v.noalias() += f * f.transpose();
    s[0] = s[1] = s[2] = 0.0;
  }
  return v;
}

Eigen::Matrix3d ParticleLineage::RunsCovariance(const int* family, const Eigen::ArrayXd& weight,
                                                const PlanarParticles& particles,
                                                const Pose2& mean) const {
  // Sorted labels: each family is one run of particles. Its sums are added in particle order and
  // its s s' is added to v when the run ends, in the order of the runs: the general loop's
  // operations in the general loop's order (v(r, c) += s_r s_c for r <= c, mirrored), so the same
  // bits, in one pass without the per-label scatter. A zero s adds zeros (the general loop skips
  // it: the same v). From kParallelParticles on (particle_filter.h), in fixed blocks in
  // parallel, the runs cut by the blocks' ends joined in block order: the same on any thread
  // count, within rounding of the one pass.
  const double* x = particles.x_m.data();
  const double* y = particles.y_m.data();
  const double* h = particles.heading_rad.data();
  const double* w = weight.data();
  // The families' s s' over [begin, end), into v (00, 01, 02, 11, 12, 22); with `open`, the
  // first and the last run are returned in first/last instead (they may continue in the
  // neighbouring blocks), first == last when one run fills the range.
  struct Run {
    int label = -1;
    double s[3] = {0.0, 0.0, 0.0};
  };
  auto add_family = [](const double s[3], double v[6]) {
    v[0] += s[0] * s[0];
    v[1] += s[0] * s[1];
    v[2] += s[0] * s[2];
    v[3] += s[1] * s[1];
    v[4] += s[1] * s[2];
    v[5] += s[2] * s[2];
  };
  auto runs = [&](Eigen::Index begin, Eigen::Index end, bool open, double v[6], Run* first,
                  Run* last) {
    Eigen::Index i = begin;
    bool at_first = true;
    while (i < end) {
      Run r;
      r.label = family[i];
      for (; i < end && family[i] == r.label; ++i) {
        r.s[0] += w[i] * (x[i] - mean.x_m);
        r.s[1] += w[i] * (y[i] - mean.y_m);
        r.s[2] += w[i] * AngleDiff(h[i], mean.heading_rad);
      }
      if (open && at_first) {
        *first = r;
        if (i == end) *last = r;
      } else if (open && i == end) {
        *last = r;
      } else {
        add_family(r.s, v);
      }
      at_first = false;
    }
  };
  double v[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  constexpr Eigen::Index kMaxBlocks = 256;  // on the stack; more blocks: one pass
  const Eigen::Index blocks = ParticleBlockCount(n_);
  if (UsesParticleBlocks(n_) && blocks <= kMaxBlocks) {
    // In blocks, in parallel; then, in block order, a run open at a block's end joins the next
    // block's first run when they are one family, and each block's closed runs are added.
    double part[kMaxBlocks][6];
    Run first[kMaxBlocks], last[kMaxBlocks];
    ForEachParticleBlock(n_, [&](Eigen::Index b, Eigen::Index begin, Eigen::Index end) {
      for (double& e : part[b]) e = 0.0;
      runs(begin, end, true, part[b], &first[b], &last[b]);
    });
    Run carry;
    for (Eigen::Index b = 0; b < blocks; ++b) {
      if (carry.label == first[b].label) {  // sorted labels: the same family continues
        for (int k = 0; k < 3; ++k) carry.s[k] += first[b].s[k];
      } else {
        if (carry.label >= 0) add_family(carry.s, v);
        carry = first[b];
      }
      if (last[b].label != first[b].label) {  // more than one run in the block
        add_family(carry.s, v);
        for (int k = 0; k < 6; ++k) v[k] += part[b][k];
        carry = last[b];
      }
    }
    if (carry.label >= 0) add_family(carry.s, v);
  } else {
    runs(0, n_, false, v, nullptr, nullptr);
  }
  Eigen::Matrix3d m;
  m << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
  return m;
}

}  // namespace mcb
