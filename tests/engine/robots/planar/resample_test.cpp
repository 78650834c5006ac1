// Resampling: normalised weights, unbiased copy counts for every scheme, and the variance
// ordering of Douc, Cappe & Moulines (2005).
#include "mcb/robots/planar/resample.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mcb {
namespace {

Eigen::ArrayXd TestWeights() {
  Eigen::ArrayXd lw(10);
  lw << 0.0, -0.5, -3.0, 1.2, -0.1, -7.0, 0.7, 0.3, -2.0, -1.0;
  Eigen::ArrayXd w;
  NormalizeWeights(lw, &w);
  return w;
}

TEST(NormalizeWeights, SumToOneAndGiveTheEffectiveSampleSize) {
  Eigen::ArrayXd lw(4);
  lw << -1000.0, -1000.0, -1000.0 + std::log(2.0), -INFINITY;
  Eigen::ArrayXd w;
  const double ess = NormalizeWeights(lw, &w);
  EXPECT_NEAR(w.sum(), 1.0, 1e-15);
  EXPECT_NEAR(w[2], 0.5, 1e-12);
  EXPECT_EQ(w[3], 0.0);
  EXPECT_NEAR(ess, 1.0 / (0.25 * 0.25 * 2 + 0.25), 1e-9);
}

TEST(NormalizeWeights, AllInvalidBecomesUniform) {
  Eigen::ArrayXd lw = Eigen::ArrayXd::Constant(5, -INFINITY);
  Eigen::ArrayXd w;
  EXPECT_DOUBLE_EQ(NormalizeWeights(lw, &w), 5.0);
  EXPECT_NEAR(w.sum(), 1.0, 1e-15);
}

// The log-domain form of the normalised weights (used when no resampling follows), bounded
// below at log(1e-300) like the weights it stands for; NaN and -inf go to the floor.
TEST(NormalizeWeights, RenormalizedLogWeightsAreTheLogOfTheWeights) {
  Eigen::ArrayXd lw(6);
  lw << 3.0, -1.0, 2.5, -2000.0, -INFINITY, NAN;
  Eigen::ArrayXd w;
  double log_normalizer = 0.0;
  NormalizeWeights(lw, &w, &log_normalizer);
  RenormalizeLogWeights(log_normalizer, &lw);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(lw[i], std::log(w[i]), 1e-12) << i;
  for (int i = 3; i < 6; ++i) EXPECT_DOUBLE_EQ(lw[i], std::log(1e-300)) << i;
  EXPECT_NEAR(lw.head(3).exp().sum(), 1.0, 1e-14);
}

struct CopyStats {
  std::vector<double> mean, var;
};

CopyStats Copies(ResamplingScheme scheme, const Eigen::ArrayXd& w, int n_out, int reps) {
  Rng rng = MakeStream(11, static_cast<std::uint64_t>(scheme), Purpose::kFilter);
  std::vector<int> anc;
  Eigen::ArrayXd cum;
  const auto n = static_cast<std::size_t>(w.size());
  std::vector<double> sum(n, 0.0), sq(n, 0.0);
  for (int r = 0; r < reps; ++r) {
    ResampleIndices(scheme, w, n_out, rng, &anc, &cum);
    EXPECT_EQ(anc.size(), static_cast<std::size_t>(n_out));
    std::vector<double> c(n, 0.0);
    for (int a : anc) c[static_cast<std::size_t>(a)] += 1.0;
    for (std::size_t i = 0; i < n; ++i) {
      sum[i] += c[i];
      sq[i] += c[i] * c[i];
    }
  }
  CopyStats s;
  for (std::size_t i = 0; i < n; ++i) {
    s.mean.push_back(sum[i] / reps);
    s.var.push_back(sq[i] / reps - s.mean.back() * s.mean.back());
  }
  return s;
}

// 20000 repetitions of N = 10 draws: the mean copy count of particle i has standard error
// <= sqrt(N w_i (1 - w_i) / 20000) <= 0.011; tolerance 0.06 (> 5 standard errors).
TEST(ResampleIndices, EverySchemeIsUnbiased) {
  const Eigen::ArrayXd w = TestWeights();
  for (auto scheme : {ResamplingScheme::kMultinomial, ResamplingScheme::kStratified,
                      ResamplingScheme::kSystematic, ResamplingScheme::kResidual}) {
    const CopyStats s = Copies(scheme, w, 10, 20000);
    for (Eigen::Index i = 0; i < w.size(); ++i)
      EXPECT_NEAR(s.mean[static_cast<std::size_t>(i)], 10 * w[i], 0.06)
          << "scheme " << static_cast<int>(scheme) << " particle " << i;
  }
}

TEST(ResampleIndices, SystematicAndStratifiedHaveLowerVarianceThanMultinomial) {
  const Eigen::ArrayXd w = TestWeights();
  auto total = [](const CopyStats& s) {
    double t = 0;
    for (double v : s.var) t += v;
    return t;
  };
  const double multinomial = total(Copies(ResamplingScheme::kMultinomial, w, 10, 5000));
  const double stratified = total(Copies(ResamplingScheme::kStratified, w, 10, 5000));
  const double systematic = total(Copies(ResamplingScheme::kSystematic, w, 10, 5000));
  const double residual = total(Copies(ResamplingScheme::kResidual, w, 10, 5000));
  // Multinomial's total is N (1 - sum w^2) ~ 8; the others are several times smaller.
  EXPECT_LT(stratified, 0.8 * multinomial);
  EXPECT_LT(systematic, 0.8 * multinomial);
  EXPECT_LT(residual, multinomial);
}

TEST(ResampleIndices, SortedSchemesGiveSortedIndicesAndKeepHeavyParticles) {
  Eigen::ArrayXd w = Eigen::ArrayXd::Zero(100);
  w[42] = 1.0;
  Rng rng = MakeStream(5, 0, Purpose::kFilter);
  std::vector<int> anc;
  Eigen::ArrayXd cum;
  for (auto scheme : {ResamplingScheme::kMultinomial, ResamplingScheme::kStratified,
                      ResamplingScheme::kSystematic, ResamplingScheme::kResidual}) {
    ResampleIndices(scheme, w, 100, rng, &anc, &cum);
    for (int a : anc) EXPECT_EQ(a, 42);
  }
}

}  // namespace
}  // namespace mcb
