#pragma once
// Statistics that compare sweep points, built on common random numbers: trial k of every point
// sees the same world, so per-trial differences cancel the world's noise and "A beats B" is a
// statement about the filter. Paired differences use Student's t on the per-trial differences
// (trials where either value is missing are left out).
//
// Morris statistics (Campolongo, Cariboni and Saltelli 2007 for mu*): per parameter, over the
// r elementary effects EE = (y(to) - y(from)) / delta, where y is the metric's mean over the
// point's trials and delta is in units of the parameter's range scaled to [0, 1]:
// mu = mean EE, mu* = mean |EE|, sigma = std EE; the 95% CI of mu* is the percentile interval
// of 1000 bootstrap resamples of the r effects (stream (seed, 0, kSweep, substream 2)).
#include <cstddef>
#include <vector>

#include "mcb/runner/monte_carlo.h"
#include "mcb/runner/sweep_design.h"
#include "mcb/stats/trial_metrics.h"

namespace mcb {

struct PairedDifference {
  std::uint64_t n = 0;  // trials present in both points
  double mean = 0, ci95_lo = 0, ci95_hi = 0;
};

// point - reference, over the trials both ran, for one metric.
PairedDifference Paired(const PointResult& point, const PointResult& reference, Metric metric);

struct MorrisEffect {
  std::size_t parameter = 0;
  std::size_t r = 0;  // elementary effects that had values
  double mu = 0, mu_star = 0, sigma = 0, mu_star_lo = 0, mu_star_hi = 0;
};
std::vector<MorrisEffect> Morris(const JobResult& result, const SweepDesign& design, Metric metric);

}  // namespace mcb
