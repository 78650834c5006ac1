#pragma once
// What the regression gate (`mcbench gate`) compares and how far a metric may move before it is
// a regression: each metric's direction and tolerance, with documented defaults that the command
// line (`--tolerance METRIC=5%`, `--tolerance METRIC=0.002`) and a JSON gate file override.
//
// Default directions and tolerances: the metric table (mcb/stats/metric_table.h; `mcbench
// metrics` prints it, README "CI gate" shows it). A relative tolerance is a fraction of the
// baseline's value, or of its distance from 1 for the NEES/NIS means; an absolute one is in the
// metric's units. Informational metrics never fail.
// Timing regressions warn; they fail the gate only with `fail_on_timing`.
//
// Gate file (JSON): {"version": 1, "tolerances": {"position_rmse": "3%", "lost": 0.05},
//   "fail_on_timing": false, "ignore": ["converged_step"]}; a tolerance is a number (absolute)
// or a string "5%" (relative) or "0.002" (absolute). Unknown fields and metric names are
// rejected by name.
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mcb/core/input_error.h"

namespace mcb::gate {

enum class Direction { kLowerIsBetter, kHigherIsBetter, kCloserToOneIsBetter, kInformational };

struct Tolerance {
  double value = 0.0;     // >= 0; a fraction when relative (5% -> 0.05)
  bool relative = false;
  // The tolerance in the metric's units given the baseline's (direction-transformed) value.
  double Absolute(double baseline_value) const;
  std::string ToString() const;  // "5%" or "0.002"
};

struct GateMetric {
  std::string name;  // a result metric name, "diverged", "errors", or a timing name
  Direction direction = Direction::kLowerIsBetter;
  Tolerance tolerance;
  bool timing = false;  // compared as a ratio of point timings, never per trial
};

struct GateOptions {
  std::vector<GateMetric> metrics;  // every metric the gate knows, defaults applied
  std::set<std::string> ignore;     // metric names left out of the comparison
  bool fail_on_timing = false;
  // The metric called `name`, or nullptr.
  const GateMetric* Find(std::string_view name) const;
};

// The metric table's directions and tolerances, in its order.
GateOptions DefaultGateOptions();

// "5%" -> {0.05, relative}; "0.002" -> {0.002, absolute}. Errors name the text and the rule
// (a non-negative finite number, optionally followed by %).
Expected<Tolerance> ParseTolerance(std::string_view text);

// "METRIC=5%": sets that metric's tolerance in `options`. Unknown metric names are rejected
// with a "did you mean" when one is close.
std::optional<InputError> ApplyToleranceOption(std::string_view option, GateOptions* options);

// A gate file's text (see above) applied over `options`. Errors name the file and JSON pointer.
std::optional<InputError> ApplyGateFile(std::string_view text, const std::string& display_name,
                                        GateOptions* options);

}  // namespace mcb::gate
