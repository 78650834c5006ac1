#pragma once
// The one table of metrics (DESIGN.md "Result"): every metric a result reports or the gate
// judges, with its name, unit, better direction, default gate tolerance, the robots it applies
// to and a one-line meaning. Metric names (MetricName/MetricFromName), the gate's directions and
// default tolerances (gate_options.h), the job spec's `metrics` validation and `mcbench metrics`
// (the README's metric table) all read it.
//
// The per-trial metrics come first, in `Metric` enum order (trial_metrics.h; checked at compile
// time), then the failure fractions and the timing metrics, which the gate judges but which are
// not per-trial values. Adding a per-trial metric is one enum value, one table entry (at the
// same position) and its computation in TrialMetricsBuilder; README.md is then regenerated with
// `mcbench metrics --markdown` (a test fails until it is).
#include <span>
#include <string>
#include <string_view>

#include "mcb/stats/trial_metrics.h"

namespace mcb {

enum class Better { kLower, kHigher, kCloserToOne, kInformational };
enum class MetricKind { kTrial, kFailure, kTiming };

// Bit set of the robots a metric applies to (where it is not NaN).
inline constexpr unsigned kRailRobot = 1U, kPlanarRobot = 2U, kBothRobots = kRailRobot | kPlanarRobot;

struct MetricInfo {
  Metric id;  // the enum value for a per-trial metric; Metric::kCount otherwise
  std::string_view name;
  MetricKind kind;
  std::string_view unit;
  Better better;
  double tolerance;  // default gate tolerance, >= 0; ignored when informational
  bool relative;     // tolerance is a fraction of the baseline's value (5% -> 0.05)
  unsigned robots;   // kRailRobot | kPlanarRobot
  std::string_view doc;
};

// Every metric: the kMetricCount per-trial ones first (MetricTable()[i].id == Metric(i)), then
// "diverged", "errors" (failure fractions) and "trials_per_s", "particle_steps_per_s" (timing).
std::span<const MetricInfo> MetricTable();
// The entry of a per-trial metric (m != kCount).
const MetricInfo& InfoOf(Metric m);
// The entry called `name` (any kind), or nullptr.
const MetricInfo* FindMetricInfo(std::string_view name);

// "lower", "higher", "closer to 1", "informational".
std::string_view BetterText(Better b);
// "5%", "0.02" or "-" (informational).
std::string ToleranceText(const MetricInfo& m);
// "rail, planar", "planar" or "rail".
std::string RobotsText(unsigned robots);

// The README's metric table (`mcbench metrics --markdown`): a header and one row per metric.
std::string MetricTableMarkdown();

}  // namespace mcb
