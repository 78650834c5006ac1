#pragma once
// Renderings of a GateReport (gate.h): a Markdown report for humans (stdout, PR comments), JSON
// verdicts and JUnit XML for CI systems.
//
// Markdown: a verdict heading, the warnings as a list, then one table row per (point, metric):
//   | point | metric | baseline | current | change | 95% CI | tolerance | verdict |
// with marks ✅ pass, 🟢 improved, ⚠️ inconclusive / slower (timing, warn only), ❌ regressed,
// ❓ missing, 🆕 new, ℹ️ info. Timing changes are ratios (0.80x).
// JSON: {"version": 1, "verdict": "pass"|"regression", "exit_code", "paired",
//   "timings_comparable", "regressions", "timing_regressions", "warnings": [...],
//   "rows": [{"point", "params": {path: value}, "metric", "kind": "accuracy"|"timing",
//   "direction", "method", "baseline", "current", "change", "change_rel", "ci95": [lo, hi],
//   "mann_whitney_p", "n", "tolerance", "tolerance_abs", "verdict", "fails"}]}; NaN -> null.
// JUnit: one <testsuite name="mcbench gate"> with a <testcase classname=POINT name=METRIC> per
// row; failing rows carry a <failure>, informational/new rows a <skipped/>; warnings go to
// <system-out>. Text is XML-escaped.
#include <string>

#include "mcb/gate/gate.h"

namespace mcb::gate {

std::string GateMarkdown(const GateReport& report);
std::string GateJson(const GateReport& report);
std::string GateJunit(const GateReport& report);

}  // namespace mcb::gate
