// Resampling schemes after Douc, Cappe & Moulines (2005), "Comparison of resampling schemes for
// particle filtering", and Thrun, Burgard & Fox, Probabilistic Robotics, Table 4.4 (the
// low-variance / systematic sampler).
#include "mcb/filters/resample.h"

#include <algorithm>
#include <cmath>

#include "mcb/core/input_error.h"

namespace mcb {

double NormalizeWeights(const Eigen::ArrayXd& log_weight, Eigen::ArrayXd* weight) {
  const Eigen::Index n = log_weight.size();
  weight->resize(n);
  double max_lw = -INFINITY;
  for (Eigen::Index i = 0; i < n; ++i)
    if (log_weight[i] > max_lw) max_lw = log_weight[i];  // NaN never compares greater
  if (!std::isfinite(max_lw)) {
    weight->setConstant(n > 0 ? 1.0 / static_cast<double>(n) : 0.0);
    return static_cast<double>(n);
  }
  *weight = (log_weight - max_lw).exp();
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(log_weight[i] > -INFINITY)) (*weight)[i] = 0.0;  // -inf or NaN
  const double sum = weight->sum();  // >= 1: the max particle has weight exp(0)
  *weight /= sum;
  return 1.0 / weight->square().sum();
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
