#pragma once
// Weight normalisation, effective sample size and the four classic resampling schemes
// (Douc, Cappe & Moulines, "Comparison of resampling schemes for particle filtering", 2005).
// All schemes are unbiased: the expected number of copies of particle i is n_out * w_i.
// Systematic and stratified have lower variance than multinomial; residual lies in between.
#include <Eigen/Core>
#include <vector>

#include "mcb/core/random.h"

namespace mcb {

enum class ResamplingScheme { kMultinomial, kStratified, kSystematic, kResidual };

// weight = exp(log_weight - max) / sum. Returns the effective sample size 1 / sum(w^2), in
// [1, n] (0 for n = 0). Non-finite log-weights (NaN, -inf) and those more than 707 below the
// largest (relative weight < 1e-307) get weight 0; if no log-weight is finite the weights are
// set uniform. `weight` is resized to log_weight.size() (no allocation when already that size).
// log_normalizer (optional): max + log(sum), so that log(w_i) = log_weight_i - *log_normalizer;
// NaN when the weights were set uniform.
double NormalizeWeights(const Eigen::ArrayXd& log_weight, Eigen::ArrayXd* weight,
                        double* log_normalizer = nullptr);

// The particle filter's normalisation of its log-weights lw (n of them) into w, with the ESS
// returned, lw renormalised in place (as RenormalizeLogWeights) and mean_sums the weighted sums
// of x, y, cos_h and sin_h, in three passes (simd_kernels.h, NormalizeFilterWeights).
// From kParallelParticles on (particle_filter.h), this and NormalizeWeights work in fixed blocks
// in parallel and combine the blocks' sums in block order: the same on any thread count, within
// rounding of the one-pass result.
double NormalizeFilterWeights(double* lw, double* w, const double* x, const double* y,
                              const double* cos_h, const double* sin_h, std::size_t n,
                              double* log_normalizer, double mean_sums[4]);

// NormalizeWeights(base + phi * loglik, .)'s return value, bit for bit, in fewer stores (the
// log-weights are not kept, the normalised weights only squared): the progressive correction's
// bisection (tempering.h) asks it nine times per stage. scratch_lw, scratch_w: reused columns
// (their contents are unspecified afterwards).
double TemperedEss(const Eigen::ArrayXd& base, const Eigen::ArrayXd& loglik, double phi,
                   Eigen::ArrayXd* scratch_lw, Eigen::ArrayXd* scratch_w);

// TemperedEss(base, loglik, phi, .) >= target, always as that comparison decides (so the
// bisection's exponent is unchanged, bit for bit), mostly without it: an approximate ESS (a
// division-free exp within 1.1e-8 per weight, the ESS within 1e-7, in two passes instead of
// three) decides when it lies further than kTemperedEssScreen (relative) from the target, ten
// times its error bound; TemperedEss otherwise, and always from kParallelParticles on.
inline constexpr double kTemperedEssScreen = 1e-6;
bool TemperedEssAtLeast(const Eigen::ArrayXd& base, const Eigen::ArrayXd& loglik, double phi,
                        double target, Eigen::ArrayXd* scratch_lw, Eigen::ArrayXd* scratch_w);

// log_weight_i -= log_normalizer (from NormalizeWeights on the same log-weights), floored at
// log(1e-300): the log of the normalised weights without a log per particle, kept bounded. A
// NaN normaliser or log-weight gives the floor.
void RenormalizeLogWeights(double log_normalizer, Eigen::ArrayXd* log_weight);

// Draws `n_out` ancestor indices from normalised weights `weight` (sum 1, all >= 0) into
// `ancestors` (resized to n_out; its capacity is reused). Indices come out sorted for the
// stratified, systematic and residual schemes, in draw order for multinomial.
// `cumulative` is scratch (resized to weight.size()).
void ResampleIndices(ResamplingScheme scheme, const Eigen::ArrayXd& weight, Eigen::Index n_out,
                     Rng& rng, std::vector<int>* ancestors, Eigen::ArrayXd* cumulative);

// One ancestor drawn i.i.d. from the cumulative weights (cumulative.tail(1) == 1): for
// KLD-sampling, which needs draws in random order. O(log n).
int DrawFromCumulative(const Eigen::ArrayXd& cumulative, Rng& rng);

// cumulative[i] = w_0 + ... + w_i, with the last entry forced to exactly 1.
void CumulativeWeights(const Eigen::ArrayXd& weight, Eigen::ArrayXd* cumulative);

}  // namespace mcb
