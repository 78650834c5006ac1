#pragma once
// Per-trial metrics (DESIGN.md metric names) built from a trial's steps, and the rules for the
// failure flags. One TrialMetricsBuilder per trial; it keeps only per-step errors (needed for
// the per-trial p95), never the trajectory.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mcb {

struct StepRecord;

// Per-trial metrics; metric_table.h describes each (same order, checked at compile time).
enum class Metric : int {
  kPositionRmse = 0,
  kPositionMae,
  kPositionP95,
  kPositionMax,
  kHeadingRmse,
  kNeesMean,
  kNeesIn95,
  kNisMean,
  kLost,
  kConvergedStep,
  kResamples,
  kEssMean,
  kRejectedFraction,
  kCrlbPositionRmse,
  kEfficiency,
  kNeesDof,
  kNisDof,
  kNisAutocorr,
  kNisPairs,
  kNeesRefMean,
  kNeesRefIn95,
  kNeesConvergedMean,
  // Mapping (grid-mapping: stats/map_metrics.h, stats/trajectory_error.h).
  kMapCoverage,
  kMapAccuracy,
  kMapPrecision,
  kMapRecall,
  kMapIou,
  kMapKappa,
  kMapScore,
  kMapNnError,
  kAteRmse,
  kRpeRmse,
  kRelationError,  // rbpf-slam only
  kCount
};
inline constexpr int kMetricCount = static_cast<int>(Metric::kCount);
// Most per-step NEES values a trial keeps for the per-step test (TrialOutcome::nees_micro).
inline constexpr std::uint64_t kNeesCheckpoints = 512;

// "position_rmse", ... in enum order (from the metric table, metric_table.h).
std::string_view MetricName(Metric m);
// kCount when unknown or not a per-trial metric (e.g. "diverged").
Metric MetricFromName(std::string_view name);

struct TrialOutcome {
  std::array<double, kMetricCount> metrics;  // NaN where a metric does not apply
  bool lost = false;
  bool diverged = false;                     // non-finite estimate or covariance
  bool error = false;
  std::string error_message;
  std::uint64_t steps = 0;
  std::uint64_t particle_steps = 0;          // sum over steps of the particle count
  double wall_s = 0.0;                       // set by the runner
  // Per-dof NEES of every `nees_stride`-th step (entry i is step i * nees_stride), in
  // millionths, -1 where that step had none: the trial's part of the per-step across-trial
  // test (stats/consistency.h). At most kNeesCheckpoints entries; empty without NEES.
  std::uint64_t nees_stride = 0;
  std::vector<std::int64_t> nees_micro;

  TrialOutcome();
  double Get(Metric m) const { return metrics[static_cast<int>(m)]; }
};

// The outcome of a trial that could not finish (error set, no metrics), with its message.
TrialOutcome ErrorOutcome(std::string message);

struct LostRule {
  // A trial is lost when the mean position error over its last `tail_steps` steps with truth
  // exceeds `threshold_m`. converged_step: the first step from which the position error stays
  // below `converged_within_m` to the end. Each robot's values are RobotLostRule()
  // (estimator/robot_lost_rule.h), the one place they are written.
  double threshold_m = 0.0;
  int tail_steps = 0;
  double converged_within_m = 0.0;
};

class TrialMetricsBuilder {
 public:
  explicit TrialMetricsBuilder(LostRule rule);
  // Optional: room for `steps` steps up front, so that Add does not reallocate (the same result).
  void Reserve(std::size_t steps);
  void Add(const StepRecord& r);
  TrialOutcome Finish() const;

 private:
  LostRule rule_;
  std::vector<double> position_errors_m_;
  std::vector<std::uint64_t> truth_steps_;
  double sq_pos_ = 0, abs_pos_ = 0, sq_heading_ = 0;
  std::uint64_t n_heading_ = 0;
  double nees_sum_ = 0;
  std::uint64_t nees_n_ = 0, nees_in_ = 0;
  double nees_ref_sum_ = 0;  // against P plus the reference's covariance (recorded runs)
  std::uint64_t nees_ref_n_ = 0, nees_ref_in_ = 0;
  int nees_dof_ = 0;
  std::vector<std::pair<std::uint64_t, double>> nees_by_step_;  // (step, NEES per dof)
  std::vector<double> nis_standardized_;  // (NIS - d) / sqrt(2 d) per step with an update
  double nis_sum_ = 0;
  std::uint64_t nis_n_ = 0;
  std::uint64_t resamples_ = 0, steps_ = 0, particle_steps_ = 0;
  double ess_sum_ = 0;
  std::uint64_t ess_n_ = 0;
  std::uint64_t used_ = 0, rejected_ = 0;
  // Steps with truth and a bound: sum of the bound's position variance and of the squared error.
  double bound_sq_ = 0, bound_err_sq_ = 0;
  std::uint64_t bound_n_ = 0;
  std::uint64_t max_step_ = 0;
  bool diverged_ = false;
};

}  // namespace mcb
