// Metric definitions (DESIGN.md "Result"); NEES/NIS consistency after Bar-Shalom, Li and
// Kirubarajan, "Estimation with Applications to Tracking and Navigation" (2001), 5.4.2.
#include "mcb/stats/trial_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mcb/stats/step_record.h"
#include "mcb/stats/chi_square.h"
#include "mcb/stats/metric_table.h"
#include "mcb/stats/summary.h"

namespace mcb {
namespace {

// Two-sided 95% chi-square bounds for dof 1..6, computed once (pure function of dof).
struct Chi2Bounds {
  double lo[7], hi[7];
  Chi2Bounds() {
    for (int d = 1; d <= 6; ++d) {
      lo[d] = ChiSquareQuantile(0.025, d);
      hi[d] = ChiSquareQuantile(0.975, d);
    }
  }
};
const Chi2Bounds& Bounds() {
  static const Chi2Bounds b;
  return b;
}

// Lag-1 autocorrelation of a sequence around its own mean (Box and Jenkins 1976, 2.1.5): for
// independent values it is about N(0, 1/K) (K values).
struct NisAutocorrelation {
  double rho = kNaN;
  std::uint64_t pairs = 0;
};
NisAutocorrelation LagOneAutocorrelation(const std::vector<double>& u) {
  double mean = 0.0;
  for (double v : u) mean += v;
  mean /= static_cast<double>(u.size());
  double c0 = 0.0, c1 = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    c0 += (u[k] - mean) * (u[k] - mean);
    if (k + 1 < u.size()) c1 += (u[k] - mean) * (u[k + 1] - mean);
  }
  NisAutocorrelation a;
  a.pairs = u.size() - 1;
  if (c0 > 0.0) a.rho = c1 / c0;
  return a;
}

// NEES per dof in millionths, capped at 1e6 per dof so that sums over a million trials fit.
std::int64_t NeesMicro(double per_dof) {
  return static_cast<std::int64_t>(std::llround(std::min(per_dof, 1e6) * 1e6));
}

}  // namespace

std::string_view MetricName(Metric m) { return InfoOf(m).name; }

Metric MetricFromName(std::string_view name) {
  const MetricInfo* info = FindMetricInfo(name);
  return info == nullptr ? Metric::kCount : info->id;  // kCount for the non-trial metrics too
}

TrialOutcome::TrialOutcome() { metrics.fill(kNaN); }

TrialOutcome ErrorOutcome(std::string message) {
  TrialOutcome out;
  out.error = true;
  out.error_message = std::move(message);
  return out;
}

TrialMetricsBuilder::TrialMetricsBuilder(LostRule rule) : rule_(rule) {}

void TrialMetricsBuilder::Reserve(std::size_t steps) {
  position_errors_m_.reserve(steps);
  truth_steps_.reserve(steps);
  nees_by_step_.reserve(steps);
  nis_standardized_.reserve(steps);
}

void TrialMetricsBuilder::Add(const StepRecord& r) {
  ++steps_;
  particle_steps_ += static_cast<std::uint64_t>(std::max<std::int64_t>(r.particles, 0));
  used_ += static_cast<std::uint64_t>(r.measurements_used);
  rejected_ += static_cast<std::uint64_t>(r.measurements_rejected);
  if (r.resampled) ++resamples_;
  if (std::isfinite(r.ess)) {
    ess_sum_ += r.ess;
    ++ess_n_;
  }
  for (double e : r.estimate)
    if (std::isinf(e)) diverged_ = true;
  max_step_ = std::max(max_step_, r.step);
  if (r.nis_dof > 0 && std::isfinite(r.nis)) {
    nis_sum_ += r.nis;
    nis_n_ += static_cast<std::uint64_t>(r.nis_dof);
    // NIS of d dof has mean d and variance 2 d for a consistent filter (chi-square).
    nis_standardized_.push_back((r.nis - r.nis_dof) / std::sqrt(2.0 * r.nis_dof));
  }
  if (!r.has_truth) return;
  if (!std::isfinite(r.position_error_m)) {
    diverged_ = true;
    return;
  }
  if (std::isfinite(r.bound_position_sigma_m)) {
    bound_sq_ += r.bound_position_sigma_m * r.bound_position_sigma_m;
    bound_err_sq_ += r.position_error_m * r.position_error_m;
    ++bound_n_;
  }
  position_errors_m_.push_back(r.position_error_m);
  truth_steps_.push_back(r.step);
  sq_pos_ += r.position_error_m * r.position_error_m;
  abs_pos_ += r.position_error_m;
  if (std::isfinite(r.heading_error_rad)) {
    sq_heading_ += r.heading_error_rad * r.heading_error_rad;
    ++n_heading_;
  }
  if (r.nees_dof >= 1 && r.nees_dof <= 6 && std::isfinite(r.nees)) {
    nees_sum_ += r.nees / r.nees_dof;
    ++nees_n_;
    nees_dof_ = std::max(nees_dof_, r.nees_dof);
    nees_by_step_.emplace_back(r.step, r.nees / r.nees_dof);
    const auto& b = Bounds();
    if (r.nees >= b.lo[r.nees_dof] && r.nees <= b.hi[r.nees_dof]) ++nees_in_;
    if (std::isfinite(r.nees_reference)) {
      nees_ref_sum_ += r.nees_reference / r.nees_dof;
      ++nees_ref_n_;
      if (r.nees_reference >= b.lo[r.nees_dof] && r.nees_reference <= b.hi[r.nees_dof]) ++nees_ref_in_;
    }
  }
}

TrialOutcome TrialMetricsBuilder::Finish() const {
  TrialOutcome out;
  out.steps = steps_;
  out.particle_steps = particle_steps_;
  out.diverged = diverged_;
  auto set = [&](Metric m, double v) { out.metrics[static_cast<int>(m)] = v; };
  if (particle_steps_ > 0) {
    set(Metric::kResamples, static_cast<double>(resamples_));
    if (ess_n_ > 0) set(Metric::kEssMean, ess_sum_ / static_cast<double>(ess_n_));
  }
  if (used_ + rejected_ > 0)
    set(Metric::kRejectedFraction, static_cast<double>(rejected_) / static_cast<double>(used_ + rejected_));
  if (nis_n_ > 0) {
    set(Metric::kNisMean, nis_sum_ / static_cast<double>(nis_n_));
    set(Metric::kNisDof, static_cast<double>(nis_n_));
  }
  if (nis_standardized_.size() >= 3) {
    const NisAutocorrelation a = LagOneAutocorrelation(nis_standardized_);
    if (std::isfinite(a.rho)) {
      set(Metric::kNisAutocorr, a.rho);
      set(Metric::kNisPairs, static_cast<double>(a.pairs));
    }
  }
  if (!nees_by_step_.empty()) {
    // Checkpoints at every stride-th step, at most kNeesCheckpoints of them; the same steps in
    // every trial of a run with the same number of steps.
    const std::uint64_t total = max_step_ + 1;
    out.nees_stride = std::max<std::uint64_t>(1, (total + kNeesCheckpoints - 1) / kNeesCheckpoints);
    out.nees_micro.assign((total + out.nees_stride - 1) / out.nees_stride, -1);
    for (const auto& [step, per_dof] : nees_by_step_) {
      if (step % out.nees_stride != 0) continue;
      out.nees_micro[step / out.nees_stride] = NeesMicro(per_dof);
    }
  }
  const std::size_t n = position_errors_m_.size();
  if (n == 0) return out;
  const double dn = static_cast<double>(n);
  set(Metric::kPositionRmse, std::sqrt(sq_pos_ / dn));
  set(Metric::kPositionMae, abs_pos_ / dn);
  // The 95th percentile by selection (the same order statistics as a sort, without sorting).
  std::vector<double> order = position_errors_m_;
  set(Metric::kPositionP95, PercentileBySelection(order, 0.95));
  set(Metric::kPositionMax, *std::max_element(position_errors_m_.begin(), position_errors_m_.end()));
  // The bound and the efficiency over the same steps (those with truth and a bound: a kidnapped
  // run's bound stops at the kidnap).
  if (bound_n_ > 0 && bound_sq_ > 0.0) {
    const double bn = static_cast<double>(bound_n_);
    const double crlb = std::sqrt(bound_sq_ / bn);
    set(Metric::kCrlbPositionRmse, crlb);
    set(Metric::kEfficiency, std::sqrt(bound_err_sq_ / bn) / crlb);
  }
  if (n_heading_ > 0) set(Metric::kHeadingRmse, std::sqrt(sq_heading_ / static_cast<double>(n_heading_)));
  if (nees_n_ > 0) {
    set(Metric::kNeesDof, static_cast<double>(nees_dof_));
    set(Metric::kNeesMean, nees_sum_ / static_cast<double>(nees_n_));
    set(Metric::kNeesIn95, static_cast<double>(nees_in_) / static_cast<double>(nees_n_));
  }
  if (nees_ref_n_ > 0) {
    set(Metric::kNeesRefMean, nees_ref_sum_ / static_cast<double>(nees_ref_n_));
    set(Metric::kNeesRefIn95, static_cast<double>(nees_ref_in_) / static_cast<double>(nees_ref_n_));
  }
  // Lost: mean error over the last `tail_steps` steps with truth above the threshold.
  const std::size_t tail = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, rule_.tail_steps)));
  double tail_sum = 0.0;
  for (std::size_t i = n - tail; i < n; ++i) tail_sum += position_errors_m_[i];
  out.lost = diverged_ || tail_sum / static_cast<double>(tail) > rule_.threshold_m;
  set(Metric::kLost, out.lost ? 1.0 : 0.0);
  // Converged step: first step after the last step whose error was at or above the bound.
  std::size_t first_good = n;
  for (std::size_t i = n; i-- > 0;) {
    if (position_errors_m_[i] >= rule_.converged_within_m) break;
    first_good = i;
  }
  if (first_good < n) {
    const std::uint64_t converged = truth_steps_[first_good];
    set(Metric::kConvergedStep, static_cast<double>(converged));
    double sum = 0.0;
    std::uint64_t count = 0;
    for (const auto& [step, per_dof] : nees_by_step_) {
      if (step < converged) continue;
      sum += per_dof;
      ++count;
    }
    if (count > 0) set(Metric::kNeesConvergedMean, sum / static_cast<double>(count));
  }
  return out;
}

}  // namespace mcb
