#pragma once
// Two-sample statistics of the regression gate, for results that did not run the same trials
// (different seeds or trial sets), so per-trial pairing is not possible. NaN values are skipped.
#include <cstdint>
#include <span>

namespace mcb::gate {

struct MeanDifference {
  std::uint64_t n_a = 0, n_b = 0;
  double mean = 0.0;             // mean(a) - mean(b)
  double ci95_lo = 0.0, ci95_hi = 0.0;
  double dof = 0.0;              // Welch-Satterthwaite degrees of freedom (0 when not defined)
};

// Welch's unequal-variance t interval for mean(a) - mean(b) (Welch 1947). When both standard
// errors are zero (e.g. a 0/1 metric constant on both sides) the interval is [d, d]; when either
// side has fewer than 2 values and the other no spread, likewise. Empty side: NaN everywhere.
MeanDifference Welch(std::span<const double> a, std::span<const double> b);

// Two-sided p-value of the Mann-Whitney U test (Wilcoxon rank-sum) for a vs b, by the normal
// approximation with tie correction and continuity correction (Hollander & Wolfe, 2nd ed., 4.1).
// 1 when every value ties; NaN when either side is empty.
double MannWhitneyP(std::span<const double> a, std::span<const double> b);

}  // namespace mcb::gate
