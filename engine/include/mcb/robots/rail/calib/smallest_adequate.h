#pragma once
// Parsimonious choice along a grid of candidates (lags, delays): the smallest candidate whose fit
// is not significantly worse than the best one's. A lag or delay that the data cannot tell apart
// from a smaller one (the run is too slow for it to show) is not trusted: it would be
// extrapolated to runs that are fast enough for it to matter. This is the one-standard-error
// rule (Breiman, Friedman, Olshen & Stone, "Classification and Regression Trees" (1984), 3.4.3)
// with a paired test whose standard error comes from batch means, so that correlated
// residuals (a slowly varying speed error) do not make small differences look significant
// (Law & Kelton, "Simulation Modeling and Analysis", 3rd ed. (2000), 9.5.3).
#include <vector>

namespace mcb {

struct AdequateChoiceOptions {
  int batches = 20;             // contiguous batches of samples for the standard error
  double t_critical = 1.0;
};

// losses[i][k]: the loss of candidate i (candidates ordered from the smallest) on sample k; NaN
// when sample k does not count for candidate i. Candidate i is adequate when the mean of
// losses[i][k] - losses[best][k] over the samples both count, taken in `batches` contiguous
// batches, is at most t_critical standard errors of those batch means above zero. Returns the
// smallest adequate index (best itself when no smaller one is; best when there are fewer than
// two samples per batch). Preconditions: 0 <= best < losses.size(), rows of equal length.
int SmallestAdequate(const std::vector<std::vector<double>>& losses, int best,
                     const AdequateChoiceOptions& options = {});

}  // namespace mcb
