// Renderings of the gate report (gate_report.h). JUnit XML as Jenkins/GitLab read it
// (testsuites > testsuite > testcase with failure/skipped, system-out).
#include "mcb/gate/gate_report.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace mcb::gate {
namespace {

using ordered = nlohmann::ordered_json;

std::string Fmt(const char* format, double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "-" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string Mark(const GateRow& r) {
  switch (r.verdict) {
    case Verdict::kPass: return "✅ pass";
    case Verdict::kImproved: return r.timing ? "🟢 faster" : "🟢 improved";
    case Verdict::kInconclusive: return r.fails ? "❌ worse (strict)" : "⚠️ inconclusive";
    case Verdict::kRegressed:
      if (r.timing) return r.fails ? "❌ slower" : "⚠️ slower (warn)";
      return "❌ regressed";
    case Verdict::kMissing: return r.fails ? "❓ missing" : "❓ missing (warn)";
    case Verdict::kNew: return "🆕 new";
    case Verdict::kInfo: return "ℹ️ info";
  }
  return "?";
}

std::string DirectionName(Direction d) {
  switch (d) {
    case Direction::kLowerIsBetter: return "lower_is_better";
    case Direction::kHigherIsBetter: return "higher_is_better";
    case Direction::kCloserToOneIsBetter: return "closer_to_one_is_better";
    case Direction::kInformational: return "informational";
  }
  return "?";
}

std::string ChangeText(const GateRow& r) {
  if (r.timing) return Fmt("%.3gx", r.change);
  if (std::isnan(r.change)) return "-";
  std::string s = Fmt("%+.4g", r.change);
  if (std::isfinite(r.change_rel)) s += " (" + Fmt("%+.1f", 100.0 * r.change_rel) + "%)";
  if (r.direction == Direction::kCloserToOneIsBetter) s += " of \\|x-1\\|";
  return s;
}

std::string CiText(const GateRow& r) {
  if (std::isnan(r.ci95_lo)) return "-";
  std::string s = "[" + Fmt("%+.3g", r.ci95_lo) + ", " + Fmt("%+.3g", r.ci95_hi) + "]";
  if (r.method == Method::kPaired || r.method == Method::kWelch || r.method == Method::kIdentical)
    s += " " + MethodName(r.method);
  return s;
}

std::string Cell(std::string s) {  // Markdown table cells cannot hold '|'
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

ordered Number(double v) { return std::isfinite(v) ? ordered(v) : ordered(nullptr); }

std::string Xml(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') out += ' ';
        else out += c;
    }
  }
  return out;
}

std::string RowSummary(const GateRow& r) {
  return r.metric + " at " + r.point + ": " + VerdictName(r.verdict) + ", baseline " + Fmt("%.6g", r.baseline) +
         ", current " + Fmt("%.6g", r.current) + ", change " + ChangeText(r) + ", 95% CI " + CiText(r) +
         ", tolerance " + r.tolerance.ToString();
}

}  // namespace

std::string GateMarkdown(const GateReport& report) {
  std::string md = "## mcbench gate: ";
  if (report.failed) md += "❌ FAIL (" + std::to_string(report.regressions) + " accuracy regression(s)" +
                           (report.timing_regressions ? ", " + std::to_string(report.timing_regressions) + " timing" : "") + ")\n\n";
  else md += "✅ PASS\n\n";
  md += "baseline `" + report.baseline_name + "`, current `" + report.current_name + "`; accuracy by " +
        (report.paired ? "paired per-trial differences (same seed and trials)" : "Welch's t (unpaired)") + "\n\n";
  for (const auto& w : report.warnings) md += "- ⚠️ " + w + "\n";
  if (!report.warnings.empty()) md += "\n";
  md += "| point | metric | baseline | current | change | 95% CI | tolerance | verdict |\n";
  md += "|---|---|---:|---:|---:|---|---:|---|\n";
  for (const auto& r : report.rows) {
    md += "| " + Cell(r.point) + " | " + r.metric + " | " + Fmt("%.5g", r.baseline) + " | " + Fmt("%.5g", r.current) +
          " | " + ChangeText(r) + " | " + CiText(r) + " | " +
          (r.direction == Direction::kInformational ? std::string("-") : r.tolerance.ToString()) + " | " + Mark(r) +
          " |\n";
  }
  return md;
}

std::string GateJson(const GateReport& report) {
  ordered doc;
  doc["version"] = 1;
  doc["verdict"] = report.failed ? "regression" : "pass";
  doc["exit_code"] = report.ExitCode();
  doc["baseline"] = report.baseline_name;
  doc["current"] = report.current_name;
  doc["paired"] = report.paired;
  doc["timings_comparable"] = report.timings_comparable;
  doc["regressions"] = report.regressions;
  doc["timing_regressions"] = report.timing_regressions;
  doc["warnings"] = report.warnings;
  ordered rows = ordered::array();
  for (const auto& r : report.rows) {
    ordered params = ordered::object();
    for (const auto& [path, value] : r.params) {
      const ordered v = ordered::parse(value, nullptr, false);
      params[path] = v.is_discarded() ? ordered(value) : v;
    }
    rows.push_back({{"point", r.point},
                    {"params", params},
                    {"metric", r.metric},
                    {"kind", r.timing ? "timing" : "accuracy"},
                    {"direction", DirectionName(r.direction)},
                    {"method", MethodName(r.method)},
                    {"baseline", Number(r.baseline)},
                    {"current", Number(r.current)},
                    {"change", Number(r.change)},
                    {"change_rel", Number(r.change_rel)},
                    {"ci95", {Number(r.ci95_lo), Number(r.ci95_hi)}},
                    {"mann_whitney_p", Number(r.mann_whitney_p)},
                    {"n", r.n},
                    {"tolerance", r.tolerance.ToString()},
                    {"tolerance_abs", Number(r.tolerance_abs)},
                    {"verdict", VerdictName(r.verdict)},
                    {"fails", r.fails}});
  }
  doc["rows"] = rows;
  return doc.dump(2) + "\n";
}

std::string GateJunit(const GateReport& report) {
  int failures = 0, skipped = 0;
  for (const auto& r : report.rows) {
    failures += r.fails;
    skipped += !r.fails && (r.verdict == Verdict::kInfo || r.verdict == Verdict::kNew);
  }
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += "<testsuites name=\"mcbench gate\" tests=\"" + std::to_string(report.rows.size()) + "\" failures=\"" +
       std::to_string(failures) + "\">\n";
  x += "  <testsuite name=\"mcbench gate\" tests=\"" + std::to_string(report.rows.size()) + "\" failures=\"" +
       std::to_string(failures) + "\" errors=\"0\" skipped=\"" + std::to_string(skipped) + "\">\n";
  for (const auto& r : report.rows) {
    x += "    <testcase classname=\"" + Xml(r.point) + "\" name=\"" + Xml(r.metric) + "\"";
    if (r.fails) {
      x += ">\n      <failure message=\"" + Xml(VerdictName(r.verdict)) + "\">" + Xml(RowSummary(r)) +
           "</failure>\n    </testcase>\n";
    } else if (r.verdict == Verdict::kInfo || r.verdict == Verdict::kNew) {
      x += ">\n      <skipped message=\"" + Xml(VerdictName(r.verdict)) + "\"/>\n    </testcase>\n";
    } else {
      x += "/>\n";
    }
  }
  x += "    <system-out>";
  for (const auto& w : report.warnings) x += Xml(w) + "\n";
  x += "</system-out>\n  </testsuite>\n</testsuites>\n";
  return x;
}

}  // namespace mcb::gate
