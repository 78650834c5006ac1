#include "mcb/gate/two_sample.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "mcb/stats/chi_square.h"
#include "mcb/stats/summary.h"
#include "mcb/core/nan.h"

namespace mcb::gate {
namespace {


RunningMoments Moments(std::span<const double> v) {
  RunningMoments m;
  for (double x : v)
    if (!std::isnan(x)) m.Add(x);
  return m;
}

}  // namespace

MeanDifference Welch(std::span<const double> a, std::span<const double> b) {
  const RunningMoments ma = Moments(a), mb = Moments(b);
  MeanDifference d;
  d.n_a = ma.n();
  d.n_b = mb.n();
  if (d.n_a == 0 || d.n_b == 0) {
    d.mean = d.ci95_lo = d.ci95_hi = d.dof = kNaN;
    return d;
  }
  d.mean = ma.mean() - mb.mean();
  // Variance of each mean; a single value contributes no spread estimate (treated as 0).
  const double va = d.n_a > 1 ? ma.variance() / static_cast<double>(d.n_a) : 0.0;
  const double vb = d.n_b > 1 ? mb.variance() / static_cast<double>(d.n_b) : 0.0;
  const double se2 = va + vb;
  if (!(se2 > 0.0)) {
    d.ci95_lo = d.ci95_hi = d.mean;
    return d;
  }
  // Welch-Satterthwaite: dof = (va + vb)^2 / (va^2 / (na - 1) + vb^2 / (nb - 1)).
  double denom = 0.0;
  if (d.n_a > 1) denom += va * va / static_cast<double>(d.n_a - 1);
  if (d.n_b > 1) denom += vb * vb / static_cast<double>(d.n_b - 1);
  d.dof = std::max(1.0, se2 * se2 / denom);  // >= min(n_a, n_b) - 1 >= 1 in exact arithmetic
  const double half = StudentT975(d.dof) * std::sqrt(se2);
  d.ci95_lo = d.mean - half;
  d.ci95_hi = d.mean + half;
  return d;
}

double MannWhitneyP(std::span<const double> a, std::span<const double> b) {
  std::vector<std::pair<double, int>> all;  // value, side (0 = a)
  for (double x : a)
    if (!std::isnan(x)) all.emplace_back(x, 0);
  for (double x : b)
    if (!std::isnan(x)) all.emplace_back(x, 1);
  double na = 0, nb = 0;
  for (const auto& [x, side] : all) (side == 0 ? na : nb) += 1.0;
  if (na == 0 || nb == 0) return kNaN;
  std::sort(all.begin(), all.end());
  // Midranks; sum of ranks of a; tie term sum(t^3 - t).
  double rank_sum_a = 0.0, ties = 0.0;
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i;
    while (j < all.size() && all[j].first == all[i].first) ++j;
    const double t = static_cast<double>(j - i);
    const double midrank = (static_cast<double>(i + 1) + static_cast<double>(j)) / 2.0;
    for (std::size_t k = i; k < j; ++k)
      if (all[k].second == 0) rank_sum_a += midrank;
    ties += t * t * t - t;
    i = j;
  }
  const double n = na + nb;
  const double u = rank_sum_a - na * (na + 1.0) / 2.0;
  const double mean_u = na * nb / 2.0;
  const double var_u = na * nb / 12.0 * ((n + 1.0) - ties / (n * (n - 1.0)));
  if (!(var_u > 0.0)) return 1.0;
  const double z = std::max(0.0, std::fabs(u - mean_u) - 0.5) / std::sqrt(var_u);
  return std::erfc(z / std::sqrt(2.0));
}

}  // namespace mcb::gate
