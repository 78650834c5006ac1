// Robust scale and weight functions: Huber (1964), Tukey biweight (Beaton and Tukey 1974), the
// MAD (Hampel 1974), and the modified z-score of Iglewicz and Hoaglin (1993), which the
// ENMT482 report uses (Eq. 1).
#include "mcb/robots/rail/calib/outlier_rules.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mcb {

double HuberWeight(double u, double c) {
  const double a = std::abs(u);
  return a <= c ? 1.0 : c / a;
}

double TukeyWeight(double u, double c) {
  const double a = std::abs(u) / c;
  if (a >= 1.0) return 0.0;
  const double t = 1.0 - a * a;
  return t * t;
}

std::vector<bool> ModifiedZInliers(const std::vector<double>& e, double threshold) {
  const double m = Median(e);
  std::vector<double> d(e.size());
  for (std::size_t i = 0; i < e.size(); ++i) d[i] = std::abs(e[i] - m);
  const double mad = Median(d);
  std::vector<bool> in(e.size(), true);
  if (!(mad > 0.0)) return in;
  for (std::size_t i = 0; i < e.size(); ++i) in[i] = std::abs(0.6745 * (e[i] - m) / mad) <= threshold;
  return in;
}

std::vector<bool> LocalModifiedZInliers(const std::vector<double>& x, const std::vector<double>& z,
                                        int window, double threshold) {
  const std::size_t n = x.size();
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  const std::size_t w = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(3, window)));
  std::vector<bool> in(n, true);
  std::vector<double> set(w);
  for (std::size_t r = 0; r < n; ++r) {
    const std::size_t start = std::min(n - w, r > w / 2 ? r - w / 2 : 0);
    for (std::size_t j = 0; j < w; ++j) set[j] = z[order[start + j]];
    const double m = Median(set);
    for (std::size_t j = 0; j < w; ++j) set[j] = std::abs(z[order[start + j]] - m);
    const double mad = Median(set);
    const double zi = z[order[r]];
    in[order[r]] = !(mad > 0.0) || std::abs(0.6745 * (zi - m) / mad) <= threshold;
  }
  return in;
}

}  // namespace mcb
