#pragma once
// The regression gate: compares a current result against a baseline result (both read back with
// ResultFromJson) metric by metric, point by point, and says whether the current one regressed.
//
// Matching: points are matched by their swept params (values compared as normalised JSON); a
// baseline point missing from the current result is a failure ("missing"), a point only in the
// current result is reported ("new"). The specs must run the same world: they may differ in
// `name`, `threads`, `filter`, `trials`, `seed`, `metrics` and `sweep` (the gate ignores these),
// but a different `scenario` or spec version is bad input (the comparison would be meaningless).
//
// Accuracy metrics (per-trial values): with `w` the change oriented so that positive is worse
// (current - baseline for lower-is-better; baseline - current for higher-is-better; the change of
// |x - 1| for closer-to-one) and `tol` the tolerance in the metric's units:
//  - identical per-trial values (same trials): pass, change 0, exactly;
//  - same seed and same trial indices: the 95% Student-t CI of the per-trial paired differences;
//  - otherwise: Welch's t interval of the difference of means (Mann-Whitney p reported too).
//  Regressed when the whole CI of w lies above tol; improved when it lies below -tol;
//  inconclusive when the CI straddles tol but the point estimate is beyond it (a regression
//  only with `strict`); else pass.
// Failure counts (diverged, errors): the change of the fraction of trials, against an absolute
// tolerance (default 0). Rows appear only when either side had such trials.
// Timing (trials_per_s, particle_steps_per_s, per point): the ratio current / baseline; slower
// than the tolerance allows is a timing regression, which fails only with `fail_on_timing`.
// When engine cpu, build type, compiler, git revision or threads differ, a warning says that
// timings from different machines or builds are not comparable.
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "mcb/core/input_error.h"
#include "mcb/gate/gate_options.h"
#include "mcb/runner/monte_carlo.h"

namespace mcb::gate {

enum class Verdict { kPass, kImproved, kInconclusive, kRegressed, kMissing, kNew, kInfo };
enum class Method { kIdentical, kPaired, kWelch, kCount, kRatio, kNone };

std::string VerdictName(Verdict v);  // "pass", "improved", ...
std::string MethodName(Method m);    // "identical", "paired", "welch", "count", "ratio", "none"

struct GateRow {
  std::string point;  // "filter.particles=300, ..." or "-" without a sweep
  std::vector<std::pair<std::string, std::string>> params;
  std::string metric;
  bool timing = false;
  Direction direction = Direction::kLowerIsBetter;
  Method method = Method::kNone;
  double baseline = std::numeric_limits<double>::quiet_NaN();  // mean over trials / timing value
  double current = std::numeric_limits<double>::quiet_NaN();
  // current - baseline in the metric's units (timing: current / baseline, a ratio; closer-to-one
  // metrics: the change of the mean |x - 1|, so that negative is always closer to 1).
  double change = std::numeric_limits<double>::quiet_NaN();
  double change_rel = std::numeric_limits<double>::quiet_NaN();  // change / |baseline|
  // 95% CI of current - baseline (of |x - 1| for closer-to-one metrics); NaN for timing.
  double ci95_lo = std::numeric_limits<double>::quiet_NaN();
  double ci95_hi = std::numeric_limits<double>::quiet_NaN();
  double mann_whitney_p = std::numeric_limits<double>::quiet_NaN();  // Welch rows only
  std::uint64_t n = 0;  // paired trials, or trials of the current point
  Tolerance tolerance;
  double tolerance_abs = 0.0;  // in the metric's units (timing: in the ratio)
  Verdict verdict = Verdict::kPass;
  bool fails = false;  // this row makes the gate fail
};

struct GateReport {
  std::string baseline_name, current_name;  // display names (file paths), set by the caller
  std::vector<GateRow> rows;
  std::vector<std::string> warnings;
  bool paired = false;              // same seed and trial indices at every matched point
  bool timings_comparable = true;   // engine metadata agrees
  int regressions = 0;              // accuracy rows that fail (incl. missing)
  int timing_regressions = 0;       // timing rows slower than tolerated (fail or warn)
  bool failed = false;
  int ExitCode() const { return failed ? 1 : 0; }
};

struct CompareOptions {
  GateOptions gate = DefaultGateOptions();
  bool strict = false;  // an inconclusive change whose point estimate is worse fails too
};

// Errors (bad input, exit 2): specs that run different scenarios, a result without points.
Expected<GateReport> Compare(const JobResult& baseline, const JobResult& current,
                             const CompareOptions& options);

}  // namespace mcb::gate
