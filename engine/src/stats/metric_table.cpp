// The metric table (metric_table.h). Definitions of the per-trial values: trial_metrics.cpp.
#include "mcb/stats/metric_table.h"

#include <array>

#include "mcb/core/input_error.h"

namespace mcb {
namespace {

constexpr double kNoTolerance = 0.0;
using enum Better;
using enum MetricKind;

constexpr std::array kTable = {
    MetricInfo{Metric::kPositionRmse, "position_rmse", kTrial, "m", kLower, 0.05, true, kBothRobots,
               "root mean square position error over the steps with truth"},
    MetricInfo{Metric::kPositionMae, "position_mae", kTrial, "m", kLower, 0.05, true, kBothRobots,
               "mean absolute position error over the steps with truth"},
    MetricInfo{Metric::kPositionP95, "position_p95", kTrial, "m", kLower, 0.05, true, kBothRobots,
               "95th percentile of the trial's per-step position errors"},
    MetricInfo{Metric::kPositionMax, "position_max", kTrial, "m", kLower, 0.05, true, kBothRobots,
               "largest per-step position error"},
    MetricInfo{Metric::kHeadingRmse, "heading_rmse", kTrial, "rad", kLower, 0.05, true, kPlanarRobot,
               "root mean square heading error (wrapped to [-pi, pi))"},
    MetricInfo{Metric::kNeesMean, "nees_mean", kTrial, "per dof", kCloserToOne, 0.1, false, kBothRobots,
               "mean NEES per degree of freedom; 1 when the covariance is consistent"},
    MetricInfo{Metric::kNeesIn95, "nees_in95", kTrial, "fraction of steps", kHigher, 0.02, false, kBothRobots,
               "fraction of steps whose NEES lies inside the two-sided 95% chi-square band"},
    MetricInfo{Metric::kNisMean, "nis_mean", kTrial, "per dof", kCloserToOne, 0.1, false, kBothRobots,
               "mean NIS per degree of freedom of the used measurements; 1 when consistent"},
    MetricInfo{Metric::kLost, "lost", kTrial, "fraction of trials", kLower, 0.02, false, kBothRobots,
               "1 when the mean error over the last 20 steps with truth exceeds 0.1 m (rail) or 1 m (planar)"},
    MetricInfo{Metric::kConvergedStep, "converged_step", kTrial, "steps", kLower, 0.10, true, kBothRobots,
               "first step from which the position error stays below the bound to the end"},
    MetricInfo{Metric::kResamples, "resamples", kTrial, "count", kInformational, kNoTolerance, false,
               kPlanarRobot, "steps on which the particle filter resampled"},
    MetricInfo{Metric::kEssMean, "ess_mean", kTrial, "particles", kInformational, kNoTolerance, false,
               kPlanarRobot, "mean effective sample size of the particle filter"},
    MetricInfo{Metric::kRejectedFraction, "rejected_fraction", kTrial, "fraction of measurements",
               kInformational, kNoTolerance, false, kBothRobots,
               "fraction of measurements the filter rejected as outliers"},
    MetricInfo{Metric::kCrlbPositionRmse, "crlb_position_rmse", kTrial, "m", kInformational, kNoTolerance, false,
               kBothRobots,
               "posterior Cramer-Rao bound on position_rmse: no estimator does better on average (simulated "
               "worlds only)"},
    MetricInfo{Metric::kEfficiency, "efficiency", kTrial, "ratio", kLower, 0.05, true, kBothRobots,
               "position RMSE / crlb_position_rmse over the steps with a bound; 1 = optimal (simulated worlds "
               "only)"},
    // Inputs of the point's consistency tests (stats/consistency.h; README "Consistency").
    MetricInfo{Metric::kNeesDof, "nees_dof", kTrial, "dof", kInformational, kNoTolerance, false, kBothRobots,
               "degrees of freedom of each step's NEES (rail 1: position; planar 3: x, y, heading)"},
    MetricInfo{Metric::kNisDof, "nis_dof", kTrial, "dof", kInformational, kNoTolerance, false, kBothRobots,
               "total dimension of the accepted measurements the trial's NIS sums over"},
    MetricInfo{Metric::kNisAutocorr, "nis_autocorr", kTrial, "-", kInformational, kNoTolerance, false,
               kBothRobots,
               "lag-1 autocorrelation of the standardised NIS sequence; near 0 (within 1.96/sqrt(nis_pairs)) "
               "when the innovations are white"},
    MetricInfo{Metric::kNisPairs, "nis_pairs", kTrial, "count", kInformational, kNoTolerance, false, kBothRobots,
               "consecutive pairs of updates nis_autocorr averages over"},
    // Against a reference that has errors of its own (README "Consistency: a reference that is not truth").
    MetricInfo{Metric::kNeesRefMean, "nees_ref_mean", kTrial, "per dof", kCloserToOne, 0.1, false, kPlanarRobot,
               "nees_mean with the reference's own covariance added to the filter's (recorded runs whose "
               "reference has an estimated error: the SLAM pose)"},
    MetricInfo{Metric::kNeesRefIn95, "nees_ref_in95", kTrial, "fraction of steps", kHigher, 0.02, false,
               kPlanarRobot, "nees_in95 with the reference's own covariance added to the filter's"},
    MetricInfo{Metric::kNeesConvergedMean, "nees_converged_mean", kTrial, "per dof", kCloserToOne, 0.1, false,
               kBothRobots,
               "nees_mean over the steps from converged_step on (global localisation: the covariance once "
               "the filter has found the robot)"},
    // Mapping (filter type grid-mapping; README "Mapping"): the built map against the truth map, both
    // thresholded as map_server does; "covered" cells are known (free or occupied) in both.
    MetricInfo{Metric::kMapCoverage, "map_coverage", kTrial, "fraction of cells", kHigher, 0.02, false,
               kPlanarRobot, "fraction of the truth map's known cells the built map knows too"},
    MetricInfo{Metric::kMapAccuracy, "map_accuracy", kTrial, "fraction of cells", kHigher, 0.01, false,
               kPlanarRobot, "fraction of covered cells whose class (free/occupied) matches the truth"},
    MetricInfo{Metric::kMapPrecision, "map_precision", kTrial, "fraction of cells", kHigher, 0.02, false,
               kPlanarRobot, "covered cells occupied in both / covered cells occupied in the built map"},
    MetricInfo{Metric::kMapRecall, "map_recall", kTrial, "fraction of cells", kHigher, 0.02, false,
               kPlanarRobot, "covered cells occupied in both / covered cells occupied in the truth"},
    MetricInfo{Metric::kMapIou, "map_iou", kTrial, "fraction of cells", kHigher, 0.02, false, kPlanarRobot,
               "intersection over union of the occupied cells, over the covered cells"},
    MetricInfo{Metric::kMapKappa, "map_kappa", kTrial, "-", kHigher, 0.02, false, kPlanarRobot,
               "Cohen's kappa of occupied/free over the covered cells (1 perfect, 0 chance)"},
    MetricInfo{Metric::kMapScore, "map_score", kTrial, "bits per cell", kHigher, 0.02, false, kPlanarRobot,
               "Moravec-Martin map score, 1 + log2 P(agree) averaged over the truth's known cells (1 "
               "perfect, 0 unobserved)"},
    MetricInfo{Metric::kMapNnError, "map_nn_error_m", kTrial, "m", kLower, 0.05, true, kPlanarRobot,
               "mean of the nearest-neighbour distances covered truth walls -> map walls and map walls -> "
               "truth walls"},
    MetricInfo{Metric::kAteRmse, "ate_rmse", kTrial, "m", kLower, 0.05, true, kPlanarRobot,
               "absolute trajectory error of the mapper's pose source after rigid alignment (Sturm et al. "
               "2012)"},
    MetricInfo{Metric::kRpeRmse, "rpe_rmse", kTrial, "m", kLower, 0.05, true, kPlanarRobot,
               "relative pose error of the pose source over 1 s, translation RMSE (Sturm et al. 2012)"},
    MetricInfo{Metric::kRelationError, "relation_error_m", kTrial, "m", kLower, 0.05, true, kPlanarRobot,
               "rbpf-slam: mean translational relation error of the best particle's path between every "
               "two processed scans whose true poses lie within the laser's range (Kuemmerle et al. 2009)"},
    MetricInfo{Metric::kCount, "diverged", kFailure, "fraction of trials", kLower, 0.0, false, kBothRobots,
               "trials with a non-finite estimate or covariance"},
    MetricInfo{Metric::kCount, "errors", kFailure, "fraction of trials", kLower, 0.0, false, kBothRobots,
               "trials that stopped with an error"},
    MetricInfo{Metric::kCount, "trials_per_s", kTiming, "1/s", kHigher, 0.25, true, kBothRobots,
               "trials per second of wall time (warns; fails only with fail_on_timing)"},
    MetricInfo{Metric::kCount, "particle_steps_per_s", kTiming, "1/s", kHigher, 0.25, true, kBothRobots,
               "particles times steps per second of wall time (as trials_per_s)"},
};

constexpr bool TableMatchesEnum() {
  if (kTable.size() < static_cast<std::size_t>(kMetricCount)) return false;
  for (std::size_t i = 0; i < kTable.size(); ++i) {
    const bool trial = i < static_cast<std::size_t>(kMetricCount);
    if (trial != (kTable[i].kind == kTrial)) return false;
    if (kTable[i].id != (trial ? static_cast<Metric>(i) : Metric::kCount)) return false;
    for (std::size_t j = 0; j < i; ++j)
      if (kTable[j].name == kTable[i].name) return false;
  }
  return true;
}
static_assert(TableMatchesEnum(),
              "kTable must list every Metric in enum order, then the non-trial metrics, names unique");

}  // namespace

std::span<const MetricInfo> MetricTable() { return kTable; }

const MetricInfo& InfoOf(Metric m) { return kTable[static_cast<std::size_t>(m)]; }

const MetricInfo* FindMetricInfo(std::string_view name) {
  for (const auto& m : kTable)
    if (m.name == name) return &m;
  return nullptr;
}

std::string_view BetterText(Better b) {
  switch (b) {
    case kLower: return "lower";
    case kHigher: return "higher";
    case kCloserToOne: return "closer to 1";
    case kInformational: return "informational";
  }
  return "";
}

std::string ToleranceText(const MetricInfo& m) {
  if (m.better == kInformational) return "-";
  return m.relative ? Num(m.tolerance * 100.0) + "%" : Num(m.tolerance);
}

std::string RobotsText(unsigned robots) {
  if (robots == kBothRobots) return "rail, planar";
  return robots == kRailRobot ? "rail" : "planar";
}

std::string MetricTableMarkdown() {
  std::string out = "| metric | unit | better | default tolerance | robots | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& m : kTable) {
    out += "| " + std::string(m.name) + " | " + std::string(m.unit) + " | " + std::string(BetterText(m.better)) +
           " | " + ToleranceText(m) + " | " + RobotsText(m.robots) + " | " + std::string(m.doc) + " |\n";
  }
  return out;
}

}  // namespace mcb
