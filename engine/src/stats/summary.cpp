#include "mcb/stats/summary.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mcb/stats/chi_square.h"
#include "mcb/core/nan.h"

namespace mcb {
namespace {
}

double RunningMoments::mean() const { return n_ == 0 ? kNaN : mean_; }
double RunningMoments::variance() const {
  return n_ < 2 ? kNaN : m2_ / static_cast<double>(n_ - 1);
}
double RunningMoments::stddev() const { return std::sqrt(variance()); }

Summary::Summary()
    : mean(kNaN), std(kNaN), stderr_(kNaN), ci95_lo(kNaN), ci95_hi(kNaN), min(kNaN), p05(kNaN),
      p50(kNaN), p95(kNaN), max(kNaN) {}

double PercentileSorted(std::span<const double> sorted, double q) {
  const double h = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

double PercentileBySelection(std::span<double> values, double q) {
  const double h = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(lo), values.end());
  const double at_lo = values[lo];
  // After nth_element every entry past lo is >= values[lo]: the next order statistic is their minimum.
  const double at_hi =
      hi == lo ? at_lo : *std::min_element(values.begin() + static_cast<std::ptrdiff_t>(hi), values.end());
  return at_lo + (h - static_cast<double>(lo)) * (at_hi - at_lo);
}

Summary Summarize(std::span<const double> values) {
  Summary s;
  std::vector<double> v;
  v.reserve(values.size());
  RunningMoments m;
  for (double x : values) {
    if (std::isnan(x)) continue;
    v.push_back(x);
    m.Add(x);
  }
  s.n = m.n();
  if (s.n == 0) return s;
  std::sort(v.begin(), v.end());
  s.mean = m.mean();
  s.min = v.front();
  s.max = v.back();
  s.p05 = PercentileSorted(v, 0.05);
  s.p50 = PercentileSorted(v, 0.50);
  s.p95 = PercentileSorted(v, 0.95);
  if (s.n >= 2) {
    s.std = m.stddev();
    s.stderr_ = s.std / std::sqrt(static_cast<double>(s.n));
    const double half = StudentT975(static_cast<double>(s.n - 1)) * s.stderr_;
    s.ci95_lo = s.mean - half;
    s.ci95_hi = s.mean + half;
  } else {
    s.ci95_lo = s.ci95_hi = s.mean;
  }
  return s;
}

}  // namespace mcb
