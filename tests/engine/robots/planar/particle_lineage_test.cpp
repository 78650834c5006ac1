// ParticleLineage: the families of common ancestors and the Monte Carlo covariance of the
// weighted mean (particle_lineage.h), checked by hand on small sets.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <vector>

#include "mcb/core/random.h"

#include "mcb/robots/planar/particle_lineage.h"

namespace mcb {
namespace {

PlanarParticles Set(const std::vector<double>& x) {
  PlanarParticles p(static_cast<Eigen::Index>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    p.x_m[static_cast<Eigen::Index>(i)] = x[i];
    p.y_m[static_cast<Eigen::Index>(i)] = 0.0;
    p.heading_rad[static_cast<Eigen::Index>(i)] = 0.0;
  }
  return p;
}

Eigen::ArrayXd EqualWeights(Eigen::Index n) { return Eigen::ArrayXd::Constant(n, 1.0 / static_cast<double>(n)); }

// x deviations d, uniform weights 1/4: V_xx = sum over families (sum of d / 4)^2.
TEST(ParticleLineage, FreshParticlesAreEachTheirOwnFamily) {
  ParticleLineage lin;
  lin.Configure(2, 4);
  const PlanarParticles p = Set({-3.0, -1.0, 1.0, 3.0});
  const Eigen::Matrix3d v = lin.MeanCovariance(EqualWeights(4), p, Pose2{});
  EXPECT_DOUBLE_EQ(v(0, 0), (9.0 + 1.0 + 1.0 + 9.0) / 16.0);  // the importance-sampling variance
  EXPECT_DOUBLE_EQ(v(1, 1), 0.0);
}

TEST(ParticleLineage, CopiesOfOneAncestorMoveTogetherUntilTheLagPasses) {
  ParticleLineage lin;
  lin.Configure(2, 4);
  // Resampling 1: particles 0, 1 copy old 0; 2, 3 copy old 3. With lag 2 the families are the
  // ancestors two resamplings back, which before a second resampling are the first draws: 0, 3.
  lin.Resampled({0, 0, 3, 3});
  const PlanarParticles p = Set({-3.0, -1.0, 1.0, 3.0});
  const Eigen::Matrix3d v1 = lin.MeanCovariance(EqualWeights(4), p, Pose2{});
  EXPECT_DOUBLE_EQ(v1(0, 0), 2.0 * (4.0 / 4.0) * (4.0 / 4.0));  // families {0, 1}, {2, 3}: s = -1, +1
  // Resampling 2: every particle copies new particle 0 or 2, whose lag-1 ancestors were old 0
  // and old 3: two families again, now {0, 1, 2} (from 0) and {3} (from 2).
  lin.Resampled({0, 0, 1, 2});
  const Eigen::Matrix3d v2 = lin.MeanCovariance(EqualWeights(4), p, Pose2{});
  const double s_a = (-3.0 - 1.0 + 1.0) / 4.0, s_b = 3.0 / 4.0;
  EXPECT_DOUBLE_EQ(v2(0, 0), s_a * s_a + s_b * s_b);
  // A third resampling only from new particles 0 and 1, both copies of the first resampling's
  // particle 0: one family two resamplings back, whose sum about the mean is zero (nothing
  // left to estimate the error from at this lag).
  lin.Resampled({0, 1, 1, 0});
  EXPECT_DOUBLE_EQ(lin.MeanCovariance(EqualWeights(4), p, Pose2{})(0, 0), 0.0);
  // An injected particle is a family of its own.
  lin.Replaced(3);
  const Eigen::Matrix3d v3 = lin.MeanCovariance(EqualWeights(4), p, Pose2{});
  EXPECT_DOUBLE_EQ(v3(0, 0), ((-3.0 - 1.0 + 1.0) / 4.0) * ((-3.0 - 1.0 + 1.0) / 4.0) + 9.0 / 16.0);
}

TEST(ParticleLineage, HeadingDeviationsAreWrappedAboutTheMean) {
  ParticleLineage lin;
  lin.Configure(1, 2);
  PlanarParticles p = Set({0.0, 0.0});
  p.heading_rad[0] = 3.1;
  p.heading_rad[1] = -3.1;
  const Eigen::Matrix3d v = lin.MeanCovariance(EqualWeights(2), p, Pose2{0.0, 0.0, -3.14159265358979});
  const double d0 = 3.1 - 3.14159265358979 + 0.0, d1 = -3.1 + 3.14159265358979;
  EXPECT_NEAR(v(2, 2), (d0 * d0 + d1 * d1) / 4.0, 1e-12);
}

// Sorted family labels take the one-pass path (families as runs); the same partition under
// labels in descending order takes the general scatter loop. Both see the families in the same
// order of first appearance, so the covariances must agree bit for bit.
TEST(ParticleLineage, FamiliesAsRunsGiveTheGeneralLoopsBits) {
  constexpr int kN = 1000;
  Rng rng = MakeStream(7, 0, Purpose::kFilter);
  PlanarParticles p(kN);
  Eigen::ArrayXd w(kN);
  for (int i = 0; i < kN; ++i) {
    p.x_m[i] = rng.Normal(2.0, 0.3);
    p.y_m[i] = rng.Normal(-1.0, 0.2);
    p.heading_rad[i] = rng.Uniform(-3.14159, 3.14159);  // wraps about the mean below
    w[i] = rng.Uniform();
  }
  w /= w.sum();
  for (int lag : {1, 2, 4}) {
    ParticleLineage sorted, reversed;
    sorted.Configure(lag, kN);
    reversed.Configure(lag, kN);
    for (int r = 0; r < 3; ++r) {
      std::vector<int> a(kN), mirrored(kN);
      for (int k = 0; k < kN; ++k) a[static_cast<std::size_t>(k)] = static_cast<int>(rng.Below(kN / 8));
      std::sort(a.begin(), a.end());
      for (int k = 0; k < kN; ++k)
        mirrored[static_cast<std::size_t>(k)] = r == 0 ? kN - 1 - a[static_cast<std::size_t>(k)]
                                                       : a[static_cast<std::size_t>(k)];
      sorted.Resampled(a);
      reversed.Resampled(mirrored);
      const Pose2 mean{2.0, -1.0, 3.1};
      const Eigen::Matrix3d vs = sorted.MeanCovariance(w, p, mean);
      const Eigen::Matrix3d vr = reversed.MeanCovariance(w, p, mean);
      EXPECT_GT(vs(0, 0), 0.0);
      EXPECT_GT(vs(2, 2), 0.0);
      for (int e = 0; e < 9; ++e)
        EXPECT_EQ(std::bit_cast<std::uint64_t>(vs(e)), std::bit_cast<std::uint64_t>(vr(e)))
            << "lag " << lag << ", resampling " << r << ", element " << e;
    }
  }
}

}  // namespace
}  // namespace mcb
