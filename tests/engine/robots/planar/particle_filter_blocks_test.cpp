// The particle filter's large-N path (particle_filter.h, kParallelParticles): one filter above
// the threshold, stepped on one thread and on two (TBB arenas of each size), must give the same
// particles, weights and estimates bit for bit; and the blocks must really draw their own
// noise (the path differs from the one-stream path, and each block's noise is its own).
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "mcb/robots/planar/particle_filter.h"
#include "mcb/robots/planar/particle_lineage.h"
#include "mcb/robots/planar/resample.h"
#include "robots/planar/simd_kernels.h"
#include "support/circle_drive.h"

namespace mcb {
namespace {

struct DrivenFilter {
  PlanarParticles particles;
  Eigen::ArrayXd weights;
  std::vector<double> estimates;  // mean and covariance of every step
  int resampled = 0, tempered = 0;
};

// A robot driving a circle between four beacons, seeing three of them every step, one of them
// off every few steps (so that some steps temper).
DrivenFilter DriveBlockedCircle(int particles, int threads, int steps) {
  ParticleFilterParams p;
  p.particles = particles;
  p.motion.type = MotionModelType::kOdometry;
  const BeaconMap map = testing::CircleBeacons();
  DrivenFilter run;
  tbb::task_arena arena(threads);
  arena.execute([&] {
    PlanarParticleFilter pf(p, map, Pose2{}, MakeFreeSpace(nullptr, map, 1.0));
    Rng init = MakeStream(11, 0, Purpose::kInit);
    Rng rng = MakeStream(11, 0, Purpose::kFilter);
    pf.InitAroundPose(Pose2{1.0, 0.0, 1.5707963}, init);
    PlanarStep prev;
    prev.odom = {1.0, 0.0, 1.5707963};
    for (int k = 1; k <= steps; ++k) {
      const PlanarStep cur = testing::CircleStep(k);
      pf.Predict(prev, cur, rng);
      BeaconSighting s[3];
      testing::CircleSightings(map, cur, k, 5, s);
      const UpdateReport u = pf.Update(s, 3, rng, cur.time_s);
      run.resampled += u.resampled ? 1 : 0;
      run.tempered += u.stages > 1 ? 1 : 0;
      const PoseBelief b = pf.Estimate();
      run.estimates.insert(run.estimates.end(), {b.mean.x_m, b.mean.y_m, b.mean.heading_rad});
      for (int e = 0; e < 9; ++e) run.estimates.push_back(b.covariance(e));
      prev = cur;
    }
    run.particles = pf.particles();
    run.weights = pf.weights();
  });
  return run;
}

bool BlockTestSameBits(const double* a, const double* b, Eigen::Index n) {
  for (Eigen::Index i = 0; i < n; ++i)
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  return true;
}

void ExpectSameFilterBits(const DrivenFilter& a, const DrivenFilter& b) {
  const Eigen::Index n = a.particles.size();
  ASSERT_EQ(n, b.particles.size());
  EXPECT_TRUE(BlockTestSameBits(a.particles.x_m.data(), b.particles.x_m.data(), n));
  EXPECT_TRUE(BlockTestSameBits(a.particles.y_m.data(), b.particles.y_m.data(), n));
  EXPECT_TRUE(BlockTestSameBits(a.particles.heading_rad.data(), b.particles.heading_rad.data(), n));
  EXPECT_TRUE(BlockTestSameBits(a.particles.log_weight.data(), b.particles.log_weight.data(), n));
  EXPECT_TRUE(BlockTestSameBits(a.weights.data(), b.weights.data(), n));
  ASSERT_EQ(a.estimates.size(), b.estimates.size());
  EXPECT_TRUE(BlockTestSameBits(a.estimates.data(), b.estimates.data(),
                       static_cast<Eigen::Index>(a.estimates.size())));
}

// Above the threshold, with a short last block: 1 and 2 threads give the same bits, over steps
// that resample, regularise and temper.
TEST(ParticleFilterBlocks, OneAndTwoThreadsGiveTheSameBits) {
  const int n = static_cast<int>(kParallelParticles + kParticleBlock / 2 + 3);
  const DrivenFilter one = DriveBlockedCircle(n, 1, 12);
  const DrivenFilter two = DriveBlockedCircle(n, 2, 12);
  EXPECT_GT(one.resampled, 0);
  EXPECT_GT(one.tempered, 0);
  ExpectSameFilterBits(one, two);
  // The filter tracks the robot (the blocks' noise is noise: the estimate is where the robot is).
  const double a = 0.05 * 12;
  EXPECT_NEAR(one.estimates[one.estimates.size() - 12], std::cos(a), 0.05);
  EXPECT_NEAR(one.estimates[one.estimates.size() - 11], std::sin(a), 0.05);
}

// One move of a set started at one pose (no spread), so that the particles differ only by the
// move's noise: above the threshold block 1 does not repeat block 0's noise, and block 0's noise
// is not the one-stream path's (which a set one particle below the threshold draws).
PlanarParticles MoveBlockedSetOnce(int particles) {
  ParticleFilterParams p;
  p.particles = particles;
  p.motion.type = MotionModelType::kOdometry;
  p.init.sigma = {0.0, 0.0, 0.0};
  BeaconMap map;
  map.beacons.push_back({0, {3.0, 0.0, 0.0}, Eigen::Matrix3d::Zero()});
  PlanarParticleFilter pf(p, map, Pose2{}, MakeFreeSpace(nullptr, map, 1.0));
  Rng init = MakeStream(11, 0, Purpose::kInit);
  Rng rng = MakeStream(11, 0, Purpose::kFilter);
  pf.InitAroundPose(Pose2{}, init);
  PlanarStep prev, cur;
  cur.time_s = 0.1;
  cur.odom = {0.2, 0.01, 0.05};
  pf.Predict(prev, cur, rng);
  return pf.particles();
}

TEST(ParticleFilterBlocks, EachBlockDrawsItsOwnNoise) {
  const PlanarParticles blocked = MoveBlockedSetOnce(static_cast<int>(kParallelParticles));
  const PlanarParticles single = MoveBlockedSetOnce(static_cast<int>(kParallelParticles - 1));
  const Eigen::Index b = kParticleBlock;
  int same_as_single = 0, same_as_next_block = 0;
  for (Eigen::Index i = 0; i < b; ++i) {
    same_as_single += blocked.x_m[i] == single.x_m[i] ? 1 : 0;
    same_as_next_block += blocked.x_m[i] == blocked.x_m[b + i] ? 1 : 0;
  }
  // Sanity: the one-stream set moved with noise too (particles differ from each other).
  EXPECT_NE(single.x_m[0], single.x_m[1]);
  EXPECT_LT(same_as_single, 10);
  EXPECT_LT(same_as_next_block, 10);
}

// The normalisation in blocks (resample.h) against the one-pass kernel on the same column: the
// same weights, ESS, normaliser, renormalised log-weights and mean sums within rounding, with
// -inf log-weights and a whole block of them (weight 0 there, not uniform).
TEST(ParticleFilterBlocks, BlockedNormalisationIsTheOnePassOneWithinRounding) {
  const Eigen::Index n = kParallelParticles + 1234;
  Rng rng = MakeStream(3, 0, Purpose::kFilter);
  Eigen::ArrayXd lw(n), x(n), y(n), c(n), sn(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    lw[i] = i % 97 == 0 ? -INFINITY : -30.0 * rng.Uniform() - (i >= 2 * kParticleBlock ? 5.0 : 0.0);
    x[i] = rng.Normal();
    y[i] = rng.Normal();
    c[i] = std::cos(0.1 * static_cast<double>(i));
    sn[i] = std::sin(0.1 * static_cast<double>(i));
  }
  for (Eigen::Index i = kParticleBlock; i < 2 * kParticleBlock; ++i) lw[i] = -INFINITY;
  // Plain normalisation.
  Eigen::ArrayXd w_blocked, w_one(n);
  double ln_blocked = 0.0, ln_one = 0.0;
  const double ess_blocked = NormalizeWeights(lw, &w_blocked, &ln_blocked);
  const double ess_one = simd::NormalizeWeightsBaseline(lw.data(), w_one.data(),
                                                        static_cast<std::size_t>(n), &ln_one);
  EXPECT_NEAR(ess_blocked, ess_one, 1e-9 * ess_one);
  EXPECT_NEAR(ln_blocked, ln_one, 1e-12 * std::abs(ln_one));
  EXPECT_EQ(w_blocked[kParticleBlock + 5], 0.0);  // the block without a finite log-weight
  EXPECT_NEAR(w_blocked.sum(), 1.0, 1e-12);
  EXPECT_LT(((w_blocked - w_one).abs() / w_one.max(1e-300)).maxCoeff(), 1e-12);
  // The filter's form: the log-weights renormalised in place and the mean sums.
  Eigen::ArrayXd lw_blocked = lw, lw_one = lw, wf_blocked(n), wf_one(n);
  double sums_blocked[4], sums_one[4];
  const double fess_blocked =
      NormalizeFilterWeights(lw_blocked.data(), wf_blocked.data(), x.data(), y.data(), c.data(),
                             sn.data(), static_cast<std::size_t>(n), &ln_blocked, sums_blocked);
  const double fess_one = simd::NormalizeFilterWeightsBaseline(
      lw_one.data(), wf_one.data(), x.data(), y.data(), c.data(), sn.data(),
      static_cast<std::size_t>(n), &ln_one, sums_one);
  EXPECT_NEAR(fess_blocked, fess_one, 1e-9 * fess_one);
  EXPECT_NEAR(fess_blocked, ess_one, 1e-9 * ess_one);
  EXPECT_LT((lw_blocked - lw_one).abs().maxCoeff(), 1e-9);
  EXPECT_LT(((wf_blocked - wf_one).abs() / wf_one.max(1e-300)).maxCoeff(), 1e-12);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(sums_blocked[k], sums_one[k], 1e-12) << k;
}

// The lineage's Monte Carlo covariance in blocks (families as runs, joined across the blocks'
// ends) against the general scatter loop (the same partition under descending labels): equal
// within rounding, with runs that cross block ends and one family filling a whole block.
TEST(ParticleFilterBlocks, BlockedFamilyCovarianceIsTheGeneralOneWithinRounding) {
  const Eigen::Index n = kParallelParticles + 100;
  Rng rng = MakeStream(5, 0, Purpose::kFilter);
  PlanarParticles p(n);
  Eigen::ArrayXd w(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    p.x_m[i] = rng.Normal();
    p.y_m[i] = rng.Normal();
    p.heading_rad[i] = rng.Uniform(-3.0, 3.0);
    w[i] = rng.Uniform();
  }
  w /= w.sum();
  std::vector<int> a(static_cast<std::size_t>(n)), mirrored(a.size());
  for (auto& e : a) e = static_cast<int>(rng.Below(static_cast<std::uint64_t>(n / 40)));
  std::sort(a.begin(), a.end());
  // One family from before block 1 to after it.
  const int label = a[static_cast<std::size_t>(kParticleBlock - 10)];
  for (Eigen::Index k = kParticleBlock - 10; k < 2 * kParticleBlock + 10; ++k)
    a[static_cast<std::size_t>(k)] = label;
  std::sort(a.begin(), a.end());
  for (std::size_t k = 0; k < a.size(); ++k) mirrored[k] = static_cast<int>(n) - 1 - a[k];
  ParticleLineage sorted, reversed;
  sorted.Configure(1, n);
  reversed.Configure(1, n);
  sorted.Resampled(a);
  reversed.Resampled(mirrored);
  const Pose2 mean{0.1, -0.1, 2.9};
  const Eigen::Matrix3d vs = sorted.MeanCovariance(w, p, mean);
  const Eigen::Matrix3d vr = reversed.MeanCovariance(w, p, mean);
  EXPECT_GT(vs(0, 0), 0.0);
  EXPECT_LT((vs - vr).cwiseAbs().maxCoeff(), 1e-12 * vr.cwiseAbs().maxCoeff());
}

// Systematic resampling in blocks gives the one merge's indices: for every k the first i with
// cumulative[i] > (k + u) / n (the last index at most), with heavy and zero weights.
TEST(ParticleFilterBlocks, BlockedSystematicResamplingIsTheMergesIndices) {
  const Eigen::Index n = kParallelParticles + 77;
  Rng rng = MakeStream(9, 0, Purpose::kFilter);
  Eigen::ArrayXd w(n);
  for (Eigen::Index i = 0; i < n; ++i) w[i] = i % 3 == 0 ? 0.0 : rng.Uniform();
  w[kParticleBlock] = 0.2 * w.sum();  // one particle takes many copies, across a block's end
  w /= w.sum();
  Rng draws = MakeStream(9, 1, Purpose::kFilter);
  Rng copy = draws;
  std::vector<int> ancestors;
  Eigen::ArrayXd cumulative;
  ResampleIndices(ResamplingScheme::kSystematic, w, n, draws, &ancestors, &cumulative);
  const double shared = copy.Uniform();
  const double* c = cumulative.data();
  int mismatches = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double u = (static_cast<double>(k) + shared) / static_cast<double>(n);
    const auto expected = static_cast<int>(std::upper_bound(c, c + (n - 1), u) - c);
    mismatches += ancestors[static_cast<std::size_t>(k)] != expected ? 1 : 0;
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(std::count(ancestors.begin(), ancestors.end(), static_cast<int>(kParticleBlock)),
            kParticleBlock / 2);
}

}  // namespace
}  // namespace mcb
