#pragma once
// KLD-sampling (Fox, "Adapting the sample size in particle filters through KLD-sampling",
// IJRR 22(12), 2003): draw particles until their number exceeds the bound that keeps the
// Kullback-Leibler distance between the sample-based and the true (binned) posterior below
// epsilon with probability 1 - delta, given k occupied bins of the state space.
#include <cstdint>
#include <vector>

namespace mcb {

struct KldParams {
  bool enabled = false;      // filter.adaptive
  double epsilon = 0.05;     // KL bound
  double z_quantile = 2.33;  // upper 1 - delta standard normal quantile (delta = 0.01)
  int min_particles = 200;
  double bin_xy_m = 0.25;        // bin edge in x and y
  double bin_heading_rad = 0.25; // bin edge in heading
};

// Fox 2003 Eq. (12): n = (k - 1) / (2 eps) * (1 - 2 / (9 (k - 1)) + sqrt(2 / (9 (k - 1))) z)^3;
// 1 for k <= 1.
double KldSampleBound(int occupied_bins, double epsilon, double z_quantile);

// The set of occupied bins, as an open-addressing hash set of bin keys. Clear() and Insert() do
// not allocate once Reserve() has sized the table.
class KldBins {
 public:
  void Reserve(int max_samples);
  void Clear();
  // Adds the bin of (x, y, heading); returns true when the bin was new.
  bool Insert(double x_m, double y_m, double heading_rad, double bin_xy_m, double bin_heading_rad);
  int occupied() const { return occupied_; }

 private:
  std::vector<std::uint64_t> table_;  // 0 = empty slot
  int occupied_ = 0;
};

}  // namespace mcb
