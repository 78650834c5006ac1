// KLD-sampling bound: Fox (2003), Eq. (12) (Wilson-Hilferty approximation of the chi-square
// quantile with k - 1 degrees of freedom).
#include "mcb/robots/planar/kld_sampling.h"

#include <algorithm>
#include <cmath>

namespace mcb {

double KldSampleBound(int k, double epsilon, double z) {
  if (k <= 1) return 1.0;
  const double km1 = static_cast<double>(k - 1);
  const double a = 2.0 / (9.0 * km1);
  const double b = 1.0 - a + std::sqrt(a) * z;
  return km1 / (2.0 * epsilon) * b * b * b;
}

void KldBins::Reserve(int max_samples) {
  std::size_t size = 16;
  while (size < 2 * static_cast<std::size_t>(std::max(max_samples, 1))) size *= 2;
  table_.assign(size, 0);
  occupied_ = 0;
}

void KldBins::Clear() {
  std::fill(table_.begin(), table_.end(), 0);
  occupied_ = 0;
}

bool KldBins::Insert(double x_m, double y_m, double heading_rad, double bin_xy_m,
                     double bin_heading_rad) {
  // 21 bits per axis (offset so negative bins are positive), +1 so that no key is 0.
  auto cell = [](double v, double edge) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / edge)) + (1 << 20)) &
           0x1FFFFF;
  };
  const std::uint64_t key = ((cell(x_m, bin_xy_m) << 42) | (cell(y_m, bin_xy_m) << 21) |
                             cell(heading_rad, bin_heading_rad)) + 1;
  const std::size_t mask = table_.size() - 1;
  std::size_t slot = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 20) & mask;
  while (table_[slot] != 0) {
    if (table_[slot] == key) return false;
    slot = (slot + 1) & mask;
  }
  // The table holds at most half its slots (Reserve), so an empty slot always exists.
  table_[slot] = key;
  ++occupied_;
  return true;
}

}  // namespace mcb
