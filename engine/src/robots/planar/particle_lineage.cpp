// Lagged ancestral families and the Monte Carlo covariance of the weighted mean (Chan and Lai
// 2013; Olsson and Douc 2019).
#include "mcb/robots/planar/particle_lineage.h"

#include <algorithm>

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
  for (Eigen::Index k = 0; k < n; ++k) {
    const int a = ancestors[static_cast<std::size_t>(k)];
    scratch_[static_cast<std::size_t>(k)] = a;  // one resampling back: the parent itself
    for (int l = 1; l < lag_; ++l)
      scratch_[static_cast<std::size_t>(l * max_ + k)] =
          labels_[static_cast<std::size_t>((l - 1) * max_ + a)];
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
  if (std::is_sorted(family, family + n_)) return RunsCovariance(family, weight, particles, mean);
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
  // it: the same v).
  double v00 = 0.0, v11 = 0.0, v22 = 0.0, v01 = 0.0, v02 = 0.0, v12 = 0.0;
  auto add_family = [&](double s0, double s1, double s2) {
    v00 += s0 * s0;
    v01 += s0 * s1;
    v02 += s0 * s2;
    v11 += s1 * s1;
    v12 += s1 * s2;
    v22 += s2 * s2;
  };
  const double* x = particles.x_m.data();
  const double* y = particles.y_m.data();
  const double* h = particles.heading_rad.data();
  const double* w = weight.data();
  Eigen::Index i = 0;
  while (i < n_) {
    const int label = family[i];
    double s0 = 0.0, s1 = 0.0, s2 = 0.0;
    for (; i < n_ && family[i] == label; ++i) {
      s0 += w[i] * (x[i] - mean.x_m);
      s1 += w[i] * (y[i] - mean.y_m);
      s2 += w[i] * AngleDiff(h[i], mean.heading_rad);
    }
    add_family(s0, s1, s2);
  }
  Eigen::Matrix3d v;
  v << v00, v01, v02, v01, v11, v12, v02, v12, v22;
  return v;
}

}  // namespace mcb
