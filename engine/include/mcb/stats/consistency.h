#pragma once
// Consistency tests of a sweep point over its trials, as the estimation literature reports them
// (Bar-Shalom, Li and Kirubarajan, "Estimation with Applications to Tracking and Navigation",
// 2001, sec. 5.4.2). Inputs are the per-trial metrics (trial_metrics.h); results go into the
// result's `points[i].consistency` (result_json.h) and are explained in README "Consistency".
//
// - ANEES: with M trials of n-dof NEES, M n ANEES ~ chi-square(M n) for a consistent filter.
//   Each trial contributes its time-averaged NEES per dof (`nees_mean`); averaging over steps
//   only narrows a value's spread, so the single-step interval is conservative (wide).
// - ANIS: innovations of a consistent filter are independent over time, so the NIS summed over
//   every update of every trial is chi-square with the total measurement dimension N as dof.
//   Works without truth (recorded runs). Innovation gating trims the largest NIS values: at a
//   99.9% gate that lowers ANIS by under 1%.
// - Per step: at each checkpoint step k the across-trial ANEES_k with its own M_k n interval;
//   the figure is the fraction of checkpoint steps inside (the NEES-over-time plot).
// - Whiteness: each trial's lag-1 autocorrelation of its standardised NIS sequence, about
//   N(0, 1/K_i) for independent innovations; the trials' mean has the 95% bound
//   1.96 sqrt(sum 1/K_i) / M.
#include <cstdint>
#include <map>
#include <span>
#include <string_view>

#include "mcb/stats/step_record.h"
#include "mcb/stats/trial_metrics.h"

namespace mcb {

// kOptimistic: errors larger than the covariance says (too small a covariance);
// kPessimistic: smaller. kNone: no data.
enum class Verdict { kNone, kConsistent, kOptimistic, kPessimistic };
// "consistent", "optimistic", "pessimistic", "none".
std::string_view VerdictName(Verdict v);

// Two-sided 95% interval of chi-square(dof) / dof: the acceptance interval of a mean per dof
// over `dof` chi-square degrees of freedom. Exact quantiles up to 200 dof, then the
// Wilson-Hilferty approximation (relative error below 1e-4 there).
struct MeanPerDofInterval {
  double lo = kNaN, hi = kNaN;
};
MeanPerDofInterval ChiSquareMeanInterval95(std::uint64_t dof);

struct ChiSquareMeanTest {
  double mean_per_dof = kNaN;
  std::uint64_t samples = 0;  // trials (NEES) or updates' dimensions summed (NIS)
  std::uint64_t dof = 0;      // chi-square degrees of freedom of the sum
  MeanPerDofInterval interval;
  Verdict verdict = Verdict::kNone;
};
// The test of `mean_per_dof` whose sum over `dof` degrees of freedom is chi-square(dof).
ChiSquareMeanTest TestMeanPerDof(double mean_per_dof, std::uint64_t dof);

// The per-step NEES of a point's trials, summed per checkpoint step in integers (exact and
// order-free, so shards merge to the unsplit run's bytes).
struct StepNeesCell {
  std::int64_t sum_micro = 0;  // sum over trials of NEES per dof, in millionths
  std::uint64_t trials = 0;
};
struct StepNeesSums {
  int dof = 0;                                  // NEES dof of each step
  std::map<std::uint64_t, StepNeesCell> steps;  // step index -> sums
  void Add(const TrialOutcome& o);              // o.nees_micro at o.nees_stride
  void Merge(const StepNeesSums& other);
  bool empty() const { return steps.empty(); }
};

struct StepNeesTest {
  std::uint64_t steps = 0;   // checkpoint steps with at least one trial's NEES
  std::uint64_t inside = 0;  // of them, with ANEES_k inside its 95% interval
  double fraction = kNaN;
};
StepNeesTest TestSteps(const StepNeesSums& sums);

struct WhitenessTest {
  double autocorr = kNaN;  // mean over trials of nis_autocorr
  double bound95 = kNaN;   // |autocorr| <= bound95: white at the 95% level
  std::uint64_t trials = 0;
  bool white = false;
};

struct PointConsistency {
  ChiSquareMeanTest nees, nis;
  // The ANEES test of nees_ref_mean (NEES against the filter's plus the reference's covariance,
  // recorded runs whose reference has an estimated error); verdict kNone elsewhere.
  ChiSquareMeanTest nees_reference;
  StepNeesTest steps;
  WhitenessTest whiteness;
};

// The tests of one point from its trials' metrics (trials with an error or without the metric
// are left out) and its per-step sums.
PointConsistency TestPoint(std::span<const TrialOutcome> outcomes, const StepNeesSums& sums);

}  // namespace mcb
