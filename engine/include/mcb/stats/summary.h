#pragma once
// Summary statistics of a metric over trials (DESIGN.md "Result"): n, mean, std, stderr, ci95,
// min, p05, p50, p95, max. NaN values (metric not applicable in that trial) are skipped.
// n = 0: every statistic is NaN. n = 1: std and stderr are NaN (one value says nothing about
// spread) and ci95 = [mean, mean].
#include <cstdint>
#include <span>
#include <vector>

namespace mcb {

// Welford's running mean and variance (Welford 1962; Knuth TAOCP vol. 2, 4.2.2).
class RunningMoments {
 public:
  void Add(double x) {
    ++n_;
    const double delta = x - mean_;
    mean_ += delta / static_cast<double>(n_);
    m2_ += delta * (x - mean_);
  }
  std::uint64_t n() const { return n_; }
  double mean() const;             // NaN when n = 0
  double variance() const;         // sample variance (n - 1); NaN when n < 2
  double stddev() const;

 private:
  std::uint64_t n_ = 0;
  double mean_ = 0.0;
  double m2_ = 0.0;
};

struct Summary {
  std::uint64_t n = 0;
  double mean, std, stderr_, ci95_lo, ci95_hi, min, p05, p50, p95, max;
  Summary();
};

// Percentile by linear interpolation between order statistics (Hyndman & Fan type 7, as
// numpy's default). `sorted` must be ascending and non-empty; 0 <= q <= 1.
double PercentileSorted(std::span<const double> sorted, double q);
// The same percentile of unsorted, non-empty, NaN-free `values`, found by selection
// (std::nth_element: O(n) instead of a sort; the same two order statistics, so the same bits).
// Reorders `values`.
double PercentileBySelection(std::span<double> values, double q);

// ci95 uses Student's t with n - 1 degrees of freedom around the mean.
Summary Summarize(std::span<const double> values);

}  // namespace mcb
