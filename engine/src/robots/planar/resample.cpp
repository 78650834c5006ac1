// Resampling schemes after Douc, Cappe & Moulines (2005), "Comparison of resampling schemes for
// particle filtering", and Thrun, Burgard & Fox, Probabilistic Robotics, Table 4.4 (the
// low-variance / systematic sampler).
#include "mcb/robots/planar/resample.h"

#include <algorithm>
#include <cmath>

#include "robots/planar/fast_math_inline.h"
#include "robots/planar/particle_blocks.h"
#include "robots/planar/simd_kernels.h"
#include "mcb/core/input_error.h"

namespace mcb {

namespace {

constexpr double kLogWeightFloor = -690.7755278982137;  // log(1e-300)

// The filter's extras in the normalising pass (NormalizeFilterWeights, simd_kernels.h): lw to
// renormalise in place and the pose columns whose weighted sums the estimate starts from.
struct FilterColumns {
  double* lw = nullptr;
  const double *x = nullptr, *y = nullptr, *cos_h = nullptr, *sin_h = nullptr;
  double* mean_sums = nullptr;
};

MCB_KERNEL_INLINE double RenormalizedLogWeight(double lw, double log_normalizer) {
  const double v = lw - log_normalizer;
  return v >= kLogWeightFloor ? v : kLogWeightFloor;  // NaN (also from a NaN normaliser): floor
}

// Sums and the maximum per lane (fast::V4d), lane l taking elements l mod 4, the tail padded
// (-inf for the maximum, 0 for sums); three passes: the maximum, exp and its sum, the scaling
// (with the ESS's squares and, for the filter, the renormalised log-weights and the weighted
// sums of the pose columns).
template <bool kFilter>
MCB_KERNEL_INLINE double NormalizeColumn(const double* lw_in, double* __restrict w, std::size_t n,
                                         double* log_normalizer, const FilterColumns& f) {
  using fast::V4d;
  // Largest log-weight (NaN never compares greater; any order gives the same maximum).
  V4d lane_max = {-INFINITY, -INFINITY, -INFINITY, -INFINITY};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const V4d v = fast::Load4(lw_in + i);
    lane_max = v > lane_max ? v : lane_max;
  }
  if (i < n) {
    const V4d v = fast::LoadTail4(lw_in + i, n - i, -INFINITY);
    lane_max = v > lane_max ? v : lane_max;
  }
  const double max_lw =
      std::max(std::max(lane_max[0], lane_max[1]), std::max(lane_max[2], lane_max[3]));
  if (!std::isfinite(max_lw)) {
    for (i = 0; i < n; ++i) w[i] = 1.0 / static_cast<double>(n);
    *log_normalizer = NAN;
    if constexpr (kFilter) {
      for (i = 0; i < n; ++i) f.lw[i] = kLogWeightFloor;
      for (int k = 0; k < 4; ++k) f.mean_sums[k] = NAN;  // not summed (simd_kernels.h)
    }
    return static_cast<double>(n);
  }
  // exp(lw - max): 0 for -inf and NaN; >= 1 in total (the largest gives exp(0)).
  V4d sum{};
  for (i = 0; i + 4 <= n; i += 4) {
    const V4d e = fast::ExpNonPositive4(fast::Load4(lw_in + i) - max_lw);
    fast::Store4(w + i, e);
    sum += e;
  }
  if (i < n) {
    for (std::size_t k = i; k < n; ++k) w[k] = fast::ExpNonPositive(lw_in[k] - max_lw);
    sum += fast::LoadTail4(w + i, n - i, 0.0);
  }
  const double total = fast::Total(sum);
  const double log_norm = max_lw + std::log(total);
  *log_normalizer = log_norm;
  const double inv_total = 1.0 / total;
  V4d square{}, sx{}, sy{}, sc{}, ss{};
  auto add_means = [&](const V4d& v, std::size_t at, std::size_t count) {
    if constexpr (kFilter) {
      const bool whole = count == 4;
      sx += v * (whole ? fast::Load4(f.x + at) : fast::LoadTail4(f.x + at, count, 0.0));
      sy += v * (whole ? fast::Load4(f.y + at) : fast::LoadTail4(f.y + at, count, 0.0));
      sc += v * (whole ? fast::Load4(f.cos_h + at) : fast::LoadTail4(f.cos_h + at, count, 0.0));
      ss += v * (whole ? fast::Load4(f.sin_h + at) : fast::LoadTail4(f.sin_h + at, count, 0.0));
    }
  };
  for (i = 0; i + 4 <= n; i += 4) {
    const V4d v = fast::Load4(w + i) * inv_total;
    fast::Store4(w + i, v);
    square += v * v;
    add_means(v, i, 4);
    if constexpr (kFilter) {
      for (std::size_t k = i; k < i + 4; ++k) f.lw[k] = RenormalizedLogWeight(f.lw[k], log_norm);
    }
  }
  if (i < n) {
    for (std::size_t k = i; k < n; ++k) w[k] *= inv_total;
    const V4d v = fast::LoadTail4(w + i, n - i, 0.0);
    square += v * v;
    add_means(v, i, n - i);
    if constexpr (kFilter) {
      for (std::size_t k = i; k < n; ++k) f.lw[k] = RenormalizedLogWeight(f.lw[k], log_norm);
    }
  }
  if constexpr (kFilter) {
    f.mean_sums[0] = fast::Total(sx);
    f.mean_sums[1] = fast::Total(sy);
    f.mean_sums[2] = fast::Total(sc);
    f.mean_sums[3] = fast::Total(ss);
  }
  return 1.0 / fast::Total(square);
}

// TemperedEss (resample.h): the ESS NormalizeColumn<false> returns for lw = base + phi loglik,
// by the same operations in the same lanes (so the same bits), with lw recomputed in each pass
// instead of stored and the scaled weights only squared and summed; e = exp(lw - max) is
// scratch. n(base) when no lw is finite (the uniform weights' ESS, as NormalizeColumn).
// The maximum of lw = base + phi loglik over the column, in four lanes; `tail` gets the lw of
// the last n % 4 entries, padded with -inf (all -inf when n is a multiple of 4, which leaves the
// maximum as it is).
MCB_KERNEL_INLINE double TemperedMaxColumn(const double* base, const double* loglik, double phi,
                                           std::size_t n, double tail[4]) {
  using fast::V4d;
  V4d lane_max = {-INFINITY, -INFINITY, -INFINITY, -INFINITY};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const V4d v = fast::Load4(base + i) + phi * fast::Load4(loglik + i);
    lane_max = v > lane_max ? v : lane_max;
  }
  for (int k = 0; k < 4; ++k) tail[k] = -INFINITY;
  for (std::size_t k = i; k < n; ++k) tail[k - i] = base[k] + phi * loglik[k];
  const V4d v = fast::Load4(tail);
  lane_max = v > lane_max ? v : lane_max;
  return std::max(std::max(lane_max[0], lane_max[1]), std::max(lane_max[2], lane_max[3]));
}

MCB_KERNEL_INLINE double TemperedEssColumn(const double* base, const double* loglik, double phi,
                                           double* __restrict e, std::size_t n) {
  using fast::V4d;
  double unused_tail[4];
  const double max_lw = TemperedMaxColumn(base, loglik, phi, n, unused_tail);
  if (!std::isfinite(max_lw)) return static_cast<double>(n);
  V4d sum{};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const V4d lw = fast::Load4(base + i) + phi * fast::Load4(loglik + i);
    const V4d v = fast::ExpNonPositive4(lw - max_lw);
    fast::Store4(e + i, v);
    sum += v;
  }
  if (i < n) {
    for (std::size_t k = i; k < n; ++k)
      e[k] = fast::ExpNonPositive((base[k] + phi * loglik[k]) - max_lw);
    sum += fast::LoadTail4(e + i, n - i, 0.0);
  }
  const double inv_total = 1.0 / fast::Total(sum);
  V4d square{};
  for (i = 0; i + 4 <= n; i += 4) {
    const V4d v = fast::Load4(e + i) * inv_total;
    square += v * v;
  }
  if (i < n) {
    double t[4] = {0.0, 0.0, 0.0, 0.0};
    for (std::size_t k = i; k < n; ++k) t[k - i] = e[k] * inv_total;
    const V4d v = fast::Load4(t);
    square += v * v;
  }
  return 1.0 / fast::Total(square);
}

// TemperedEssApprox (simd_kernels.h): the maximum as TemperedEssColumn finds it, then
// (sum e)^2 / sum e^2 with e = ExpNonPositiveApprox4(lw - max) in one pass (the ESS is the same
// for weights not yet divided by their sum). Each e is within 1.1e-8 of ExpNonPositive's (itself
// within an ulp of exp), so the ratio within 4.5e-8 plus the sums' rounding.
MCB_KERNEL_INLINE double TemperedEssApproxColumn(const double* base, const double* loglik,
                                                 double phi, std::size_t n) {
  using fast::V4d;
  double t[4];  // the tail, -inf padded
  const double max_lw = TemperedMaxColumn(base, loglik, phi, n, t);
  if (!std::isfinite(max_lw)) return NAN;
  V4d sum{}, square{};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const V4d lw = fast::Load4(base + i) + phi * fast::Load4(loglik + i);
    const V4d e = fast::ExpNonPositiveApprox4(lw - max_lw);
    sum += e;
    square += e * e;
  }
  if (i < n) {
    const V4d e = fast::ExpNonPositiveApprox4(fast::Load4(t) - max_lw);  // exp(-inf) = 0
    sum += e;
    square += e * e;
  }
  const double total = fast::Total(sum);
  return total * total / fast::Total(square);
}

MCB_KERNEL_INLINE double FilterBody(double* lw, double* w, const double* x, const double* y,
                                    const double* cos_h, const double* sin_h, std::size_t n,
                                    double* log_normalizer, double mean_sums[4]) {
  return NormalizeColumn<true>(lw, w, n, log_normalizer,
                               FilterColumns{lw, x, y, cos_h, sin_h, mean_sums});
}

}  // namespace

namespace simd {
double NormalizeWeightsBaseline(const double* lw, double* w, std::size_t n,
                                double* log_normalizer) {
  return NormalizeColumn<false>(lw, w, n, log_normalizer, {});
}
MCB_TARGET_AVX2 double NormalizeWeightsAvx2(const double* lw, double* w, std::size_t n,
                                            double* log_normalizer) {
  return NormalizeColumn<false>(lw, w, n, log_normalizer, {});
}
MCB_TARGET_AVX512 double NormalizeWeightsAvx512(const double* lw, double* w, std::size_t n,
                                                double* log_normalizer) {
  return NormalizeColumn<false>(lw, w, n, log_normalizer, {});
}
double NormalizeFilterWeightsBaseline(double* lw, double* w, const double* x, const double* y,
                                      const double* cos_h, const double* sin_h, std::size_t n,
                                      double* log_normalizer, double mean_sums[4]) {
  return FilterBody(lw, w, x, y, cos_h, sin_h, n, log_normalizer, mean_sums);
}
MCB_TARGET_AVX2 double NormalizeFilterWeightsAvx2(double* lw, double* w, const double* x,
                                                  const double* y, const double* cos_h,
                                                  const double* sin_h, std::size_t n,
                                                  double* log_normalizer, double mean_sums[4]) {
  return FilterBody(lw, w, x, y, cos_h, sin_h, n, log_normalizer, mean_sums);
}
MCB_TARGET_AVX512 double NormalizeFilterWeightsAvx512(double* lw, double* w, const double* x,
                                                      const double* y, const double* cos_h,
                                                      const double* sin_h, std::size_t n,
                                                      double* log_normalizer,
                                                      double mean_sums[4]) {
  return FilterBody(lw, w, x, y, cos_h, sin_h, n, log_normalizer, mean_sums);
}
double TemperedEssBaseline(const double* base, const double* loglik, double phi, double* e,
                           std::size_t n) {
  return TemperedEssColumn(base, loglik, phi, e, n);
}
MCB_TARGET_AVX2 double TemperedEssAvx2(const double* base, const double* loglik, double phi,
                                       double* e, std::size_t n) {
  return TemperedEssColumn(base, loglik, phi, e, n);
}
MCB_TARGET_AVX512 double TemperedEssAvx512(const double* base, const double* loglik, double phi,
                                           double* e, std::size_t n) {
  return TemperedEssColumn(base, loglik, phi, e, n);
}
double TemperedEssApproxBaseline(const double* base, const double* loglik, double phi,
                                 std::size_t n) {
  return TemperedEssApproxColumn(base, loglik, phi, n);
}
MCB_TARGET_AVX2 double TemperedEssApproxAvx2(const double* base, const double* loglik, double phi,
                                             std::size_t n) {
  return TemperedEssApproxColumn(base, loglik, phi, n);
}
MCB_TARGET_AVX512 double TemperedEssApproxAvx512(const double* base, const double* loglik,
                                                 double phi, std::size_t n) {
  return TemperedEssApproxColumn(base, loglik, phi, n);
}
}  // namespace simd

namespace {

// Up to this many blocks (2^22 particles, four times a job's limit) on the stack; more: one pass.
constexpr Eigen::Index kMaxNormalizedBlocks = 256;

// Large N (particle_blocks.h): every block normalised on its own by the kernel (in parallel),
// then the blocks' normalisers combined in block order (log-sum-exp), and every block's weights
// (and renormalised log-weights) corrected by its factor (in parallel). The ESS and the mean
// sums combine from the blocks' (sum of w^2 = sum over blocks of c_b^2 / ESS_b). A block without
// a finite log-weight gets weight 0 (uniform only when no block has one).
// f.lw: the filter's log-weights (renormalised in place), or nullptr: `lw_in` only read.
double NormalizeInBlocks(const double* lw_in, double* w, std::size_t n, double* log_normalizer,
                         const FilterColumns& f) {
  const auto count = static_cast<Eigen::Index>(n);
  const Eigen::Index blocks = ParticleBlockCount(count);
  double block_norm[kMaxNormalizedBlocks], block_ess[kMaxNormalizedBlocks],
      block_sums[kMaxNormalizedBlocks][4], factor[kMaxNormalizedBlocks];
  ForEachParticleBlock(count, [&](Eigen::Index b, Eigen::Index begin, Eigen::Index end) {
    const auto m = static_cast<std::size_t>(end - begin);
    if (f.lw != nullptr) {
      block_ess[b] = simd::Dispatch(
          simd::NormalizeFilterWeightsBaseline, simd::NormalizeFilterWeightsAvx2,
          simd::NormalizeFilterWeightsAvx512, f.lw + begin, w + begin, f.x + begin, f.y + begin,
          f.cos_h + begin, f.sin_h + begin, m, &block_norm[b], block_sums[b]);
    } else {
      block_ess[b] = simd::Dispatch(simd::NormalizeWeightsBaseline, simd::NormalizeWeightsAvx2,
                                    simd::NormalizeWeightsAvx512, lw_in + begin, w + begin, m,
                                    &block_norm[b]);
    }
  });
  double max_norm = -INFINITY;
  for (Eigen::Index b = 0; b < blocks; ++b)
    if (block_norm[b] > max_norm) max_norm = block_norm[b];  // NaN: a block with no finite lw
  if (!std::isfinite(max_norm)) {  // no finite log-weight anywhere: uniform, as the kernel does
    for (std::size_t i = 0; i < n; ++i) w[i] = 1.0 / static_cast<double>(n);
    *log_normalizer = NAN;
    if (f.lw != nullptr)
      for (int k = 0; k < 4; ++k) f.mean_sums[k] = NAN;  // (the kernel floored every lw)
    return static_cast<double>(n);
  }
  double total = 0.0;
  for (Eigen::Index b = 0; b < blocks; ++b)
    if (!std::isnan(block_norm[b])) total += std::exp(block_norm[b] - max_norm);
  const double log_norm = max_norm + std::log(total);
  *log_normalizer = log_norm;
  double square = 0.0, sums[4] = {0.0, 0.0, 0.0, 0.0};
  for (Eigen::Index b = 0; b < blocks; ++b) {
    factor[b] = std::isnan(block_norm[b]) ? 0.0 : std::exp(block_norm[b] - log_norm);
    if (factor[b] == 0.0) continue;
    square += factor[b] * factor[b] / block_ess[b];
    if (f.lw != nullptr)
      for (int k = 0; k < 4; ++k) sums[k] += factor[b] * block_sums[b][k];
  }
  if (f.lw != nullptr)
    for (int k = 0; k < 4; ++k) f.mean_sums[k] = sums[k];
  ForEachParticleBlock(count, [&](Eigen::Index b, Eigen::Index begin, Eigen::Index end) {
    const double c = factor[b];
    for (Eigen::Index i = begin; i < end; ++i) w[i] *= c;
    if (f.lw != nullptr) {
      // lw - log_norm = (lw - block_norm) - (log_norm - block_norm), floored again.
      const double shift = std::isnan(block_norm[b]) ? 0.0 : log_norm - block_norm[b];
      for (Eigen::Index i = begin; i < end; ++i)
        f.lw[i] = RenormalizedLogWeight(f.lw[i], shift);
    }
  });
  return 1.0 / square;
}

}  // namespace

double NormalizeFilterWeights(double* lw, double* w, const double* x, const double* y,
                              const double* cos_h, const double* sin_h, std::size_t n,
                              double* log_normalizer, double mean_sums[4]) {
  const auto count = static_cast<Eigen::Index>(n);
  if (UsesParticleBlocks(count) && ParticleBlockCount(count) <= kMaxNormalizedBlocks)
    return NormalizeInBlocks(lw, w, n, log_normalizer,
                             FilterColumns{lw, x, y, cos_h, sin_h, mean_sums});
  return simd::Dispatch(simd::NormalizeFilterWeightsBaseline, simd::NormalizeFilterWeightsAvx2,
                        simd::NormalizeFilterWeightsAvx512, lw, w, x, y, cos_h, sin_h, n,
                        log_normalizer, mean_sums);
}

double NormalizeWeights(const Eigen::ArrayXd& log_weight, Eigen::ArrayXd* weight,
                        double* log_normalizer) {
  const Eigen::Index n = log_weight.size();
  weight->resize(n);
  double log_norm = NAN;
  const double ess = n == 0 ? 0.0
                     : UsesParticleBlocks(n) && ParticleBlockCount(n) <= kMaxNormalizedBlocks
                         ? NormalizeInBlocks(log_weight.data(), weight->data(),
                                             static_cast<std::size_t>(n), &log_norm, {})
                         : simd::Dispatch(simd::NormalizeWeightsBaseline,
                                          simd::NormalizeWeightsAvx2, simd::NormalizeWeightsAvx512,
                                          log_weight.data(),
                                          weight->data(), static_cast<std::size_t>(n), &log_norm);
  if (log_normalizer != nullptr) *log_normalizer = log_norm;
  return ess;
}

double TemperedEss(const Eigen::ArrayXd& base, const Eigen::ArrayXd& loglik, double phi,
                   Eigen::ArrayXd* scratch_lw, Eigen::ArrayXd* scratch_w) {
  const Eigen::Index n = base.size();
  if (n == 0 || UsesParticleBlocks(n)) {  // the blocked normalisation's ESS (its own sums)
    *scratch_lw = base + phi * loglik;
    return NormalizeWeights(*scratch_lw, scratch_w);
  }
  scratch_w->resize(n);
  return simd::Dispatch(simd::TemperedEssBaseline, simd::TemperedEssAvx2, simd::TemperedEssAvx512,
                        base.data(), loglik.data(), phi, scratch_w->data(),
                        static_cast<std::size_t>(n));
}

bool TemperedEssAtLeast(const Eigen::ArrayXd& base, const Eigen::ArrayXd& loglik, double phi,
                        double target, Eigen::ArrayXd* scratch_lw, Eigen::ArrayXd* scratch_w) {
  const Eigen::Index n = base.size();
  if (n > 0 && !UsesParticleBlocks(n)) {
    const double approx = simd::Dispatch(
        simd::TemperedEssApproxBaseline, simd::TemperedEssApproxAvx2,
        simd::TemperedEssApproxAvx512, base.data(), loglik.data(), phi,
        static_cast<std::size_t>(n));
    // The approximation lies within 1e-7 of the true ESS and TemperedEss far closer (below
    // kParallelParticles the sums' rounding is under 1e-11), so beyond the margin the two
    // comparisons cannot come out differently.
    if (approx >= target * (1.0 + kTemperedEssScreen)) return true;
    if (approx <= target * (1.0 - kTemperedEssScreen)) return false;
  }
  return TemperedEss(base, loglik, phi, scratch_lw, scratch_w) >= target;
}

void RenormalizeLogWeights(double log_normalizer, Eigen::ArrayXd* log_weight) {
  double* lw = log_weight->data();
  for (Eigen::Index i = 0; i < log_weight->size(); ++i)
    lw[i] = RenormalizedLogWeight(lw[i], log_normalizer);
}

void CumulativeWeights(const Eigen::ArrayXd& weight, Eigen::ArrayXd* cumulative) {
  const Eigen::Index n = weight.size();
  cumulative->resize(n);
  double acc = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    acc += weight[i];
    (*cumulative)[i] = acc;
  }
  if (n > 0) (*cumulative)[n - 1] = 1.0;
}

int DrawFromCumulative(const Eigen::ArrayXd& cumulative, Rng& rng) {
  const double u = rng.Uniform();
  const double* begin = cumulative.data();
  const double* end = begin + cumulative.size();
  const double* it = std::upper_bound(begin, end, u);
  return static_cast<int>(std::min<std::ptrdiff_t>(it - begin, cumulative.size() - 1));
}

namespace {

// Ancestors for the sorted points u_k = (k + offset_k) / n_out, by one merge over the
// cumulative weights. `same_offset`: one offset for all k (systematic) or one per k (stratified).
void MergeSorted(const Eigen::ArrayXd& cumulative, Eigen::Index n_out, bool same_offset, Rng& rng,
                 int* out) {
  const double inv_n = 1.0 / static_cast<double>(n_out);
  const double shared = rng.Uniform();
  const Eigen::Index n = cumulative.size();
  Eigen::Index i = 0;
  for (Eigen::Index k = 0; k < n_out; ++k) {
    const double u = (static_cast<double>(k) + (same_offset ? shared : rng.Uniform())) * inv_n;
    while (i < n - 1 && cumulative[i] <= u) ++i;
    out[k] = static_cast<int>(i);
  }
}

}  // namespace

void ResampleIndices(ResamplingScheme scheme, const Eigen::ArrayXd& weight, Eigen::Index n_out,
                     Rng& rng, std::vector<int>* ancestors, Eigen::ArrayXd* cumulative) {
  MCB_ASSERT(weight.size() > 0 && n_out >= 0, "resampling needs at least one particle");
  ancestors->resize(static_cast<std::size_t>(n_out));
  int* out = ancestors->data();
  switch (scheme) {
    case ResamplingScheme::kMultinomial:
      CumulativeWeights(weight, cumulative);
      for (Eigen::Index k = 0; k < n_out; ++k) out[k] = DrawFromCumulative(*cumulative, rng);
      return;
    case ResamplingScheme::kStratified:
      CumulativeWeights(weight, cumulative);
      MergeSorted(*cumulative, n_out, false, rng, out);
      return;
    case ResamplingScheme::kSystematic:
      CumulativeWeights(weight, cumulative);
      if (UsesParticleBlocks(n_out)) {
        // In blocks: each block's first ancestor by binary search, then the merge from there.
        // The merge's answer for u is the first i < n - 1 with cumulative[i] > u (else n - 1),
        // which is what the search finds: the same indices as one merge.
        const double inv_n = 1.0 / static_cast<double>(n_out);
        const double shared = rng.Uniform();
        const double* c = cumulative->data();
        const Eigen::Index n = cumulative->size();
        ForEachParticleBlock(n_out, [&](Eigen::Index, Eigen::Index begin, Eigen::Index end) {
          const double u0 = (static_cast<double>(begin) + shared) * inv_n;
          Eigen::Index i = std::upper_bound(c, c + (n - 1), u0) - c;
          for (Eigen::Index k = begin; k < end; ++k) {
            const double u = (static_cast<double>(k) + shared) * inv_n;
            while (i < n - 1 && c[i] <= u) ++i;
            out[k] = static_cast<int>(i);
          }
        });
        return;
      }
      MergeSorted(*cumulative, n_out, true, rng, out);
      return;
    case ResamplingScheme::kResidual: {
      // floor(n_out w_i) deterministic copies, then the remainder drawn multinomially from the
      // residual weights n_out w_i - floor(n_out w_i) (Liu & Chen 1998).
      const Eigen::Index n = weight.size();
      const double dn = static_cast<double>(n_out);
      Eigen::Index k = 0;
      cumulative->resize(n);
      double residual_sum = 0.0;
      for (Eigen::Index i = 0; i < n; ++i) {
        const double expected = dn * weight[i];
        const auto copies = static_cast<Eigen::Index>(std::floor(expected));
        for (Eigen::Index c = 0; c < copies && k < n_out; ++c) out[k++] = static_cast<int>(i);
        residual_sum += expected - static_cast<double>(copies);
        (*cumulative)[i] = residual_sum;
      }
      const Eigen::Index deterministic = k;
      if (k < n_out) {
        if (residual_sum > 0.0) {
          *cumulative /= residual_sum;
        } else {
          CumulativeWeights(weight, cumulative);
        }
        (*cumulative)[n - 1] = 1.0;
        for (; k < n_out; ++k) out[k] = DrawFromCumulative(*cumulative, rng);
        std::sort(out + deterministic, out + n_out);
        std::inplace_merge(out, out + deterministic, out + n_out);
      }
      return;
    }
  }
}

}  // namespace mcb
