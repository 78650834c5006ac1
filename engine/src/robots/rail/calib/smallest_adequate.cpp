// One-standard-error rule with a batch-means paired test; see the header for the sources.
#include "mcb/robots/rail/calib/smallest_adequate.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "mcb/core/input_error.h"

namespace mcb {

namespace {

// Whether candidate row `a` is not significantly worse than row `b`.
bool Adequate(const std::vector<double>& a, const std::vector<double>& b,
              const AdequateChoiceOptions& o) {
  std::vector<std::size_t> both;
  both.reserve(a.size());
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::isfinite(a[k]) && std::isfinite(b[k])) both.push_back(k);
  const auto batches = static_cast<std::size_t>(o.batches);
  if (batches < 2 || both.size() < 2 * batches) return false;
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t j = 0; j < batches; ++j) {
    const std::size_t lo = both.size() * j / batches, hi = both.size() * (j + 1) / batches;
    double d = 0.0;
    for (std::size_t i = lo; i < hi; ++i) d += a[both[i]] - b[both[i]];
    d /= static_cast<double>(hi - lo);
    sum += d;
    sum2 += d * d;
  }
  const double n = static_cast<double>(batches);
  const double mean = sum / n;
  const double var = std::max(0.0, (sum2 - n * mean * mean) / (n - 1.0));
  return mean <= o.t_critical * std::sqrt(var / n);
}

}  // namespace

int SmallestAdequate(const std::vector<std::vector<double>>& losses, int best,
                     const AdequateChoiceOptions& options) {
  MCB_ASSERT(best >= 0 && static_cast<std::size_t>(best) < losses.size(),
             "SmallestAdequate: best is not a candidate");
  const auto& b = losses[static_cast<std::size_t>(best)];
  for (int i = 0; i < best; ++i)
    if (Adequate(losses[static_cast<std::size_t>(i)], b, options)) return i;
  return best;
}

}  // namespace mcb
