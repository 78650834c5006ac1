#include "mcb/report/report_html.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "mcb/core/file_read.h"
#include "report/plot_json.h"

namespace mcb::report {
namespace {

// JavaScript inside <script>: only "</script" (any case) would end the element early; it can
// only occur inside a string or a regular expression there, where "<\/script" means the same.
// Nothing else is touched ("</" alone is common in regular expressions such as /</g).
std::string ScriptSafe(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && i + 7 < text.size() && text[i + 1] == '/') {
      std::string word(text.substr(i + 2, 6));
      for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (word == "script") {
        out += "<\\/";
        ++i;
        continue;
      }
    }
    out += text[i];
  }
  return out;
}

// JSON inside <script type="application/json">: "<" occurs only in strings, where "\u003c"
// means the same, so no tag (nor "<!--") can appear in it at all.
std::string JsonScriptSafe(std::string_view json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<') out += "\\u003c";
    else out += c;
  }
  return out;
}

std::string Fmt(const Json& v) {
  if (!v.is_number() || !std::isfinite(v.get<double>())) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v.get<double>());
  return buf;
}

constexpr const char* kStyle =
    "body{font-family:system-ui,sans-serif;margin:1.5rem;color:#222}"
    "table{border-collapse:collapse;margin:1rem 0;font-size:0.9rem}"
    "th,td{border:1px solid #ccc;padding:0.25rem 0.5rem;text-align:left}"
    "th{background:#f3f3f3}td.num{text-align:right;font-variant-numeric:tabular-nums}"
    ".plot{margin:1.5rem 0}.fail{color:#b00}.pass{color:#070}";

}  // namespace

std::string HtmlEscape(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

Expected<VendorScripts> LoadVendorScripts(const std::filesystem::path& dir) {
  VendorScripts v;
  for (auto [file, text] : {std::pair{"vega.min.js", &v.vega}, std::pair{"vega-lite.min.js", &v.vega_lite},
                            std::pair{"vega-embed.min.js", &v.vega_embed}}) {
    std::error_code ec;
    if (!std::filesystem::exists(dir / file, ec))
      return InputError{(dir / file).string(),
                        "missing; the build copies the vendored Vega scripts there "
                        "(cmake --build build/release --target mcbench, after scripts/install-deps.sh)",
                        "missing_vendor"};
    auto bytes = ReadFileBytes(dir / file, (dir / file).string());
    if (!bytes.ok()) return bytes.error();
    *text = std::move(*bytes);
  }
  return v;
}

Expected<std::string> ResultSummaryHtml(std::string_view result_json, const std::string& display_name) {
  const Json r = Json::parse(result_json, nullptr, false);
  if (r.is_discarded() || !r.is_object() || !r.contains("points"))
    return InputError{display_name, "not a result document", "bad_result"};
  std::ostringstream out;
  out << "<p>job <b>" << HtmlEscape(r.value("name", "")) << "</b>, seed " << (r.contains("seed") ? r["seed"].dump() : "-")
      << ", " << r.value("trials", 0) << " trial(s) per point, " << r["points"].size() << " point(s)";
  if (r.contains("sweep") && r["sweep"].is_object())
    out << ", sweep " << HtmlEscape(r["sweep"].value("method", ""));
  out << "</p>\n<table class=\"summary\"><thead><tr><th>point</th><th>metric</th><th>unit</th>"
         "<th>mean</th><th>95% CI</th><th>p50</th><th>p95</th><th>n</th></tr></thead><tbody>\n";
  for (const Json& p : r["points"]) {
    const std::string label = HtmlEscape(PointLabel(p));
    if (!p.contains("metrics")) continue;
    for (const auto& [name, m] : p["metrics"].items()) {
      std::string ci = "-";
      if (m.contains("ci95") && m["ci95"].size() == 2) ci = "[" + Fmt(m["ci95"][0]) + ", " + Fmt(m["ci95"][1]) + "]";
      out << "<tr><td>" << label << "</td><td>" << HtmlEscape(name) << "</td><td>"
          << HtmlEscape(MetricUnit(name)) << "</td><td class=\"num\">" << Fmt(m.value("mean", Json()))
          << "</td><td class=\"num\">" << ci << "</td><td class=\"num\">" << Fmt(m.value("p50", Json()))
          << "</td><td class=\"num\">" << Fmt(m.value("p95", Json())) << "</td><td class=\"num\">"
          << m.value("n", 0) << "</td></tr>\n";
    }
    if (p.contains("failures"))
      out << "<tr><td>" << label << "</td><td>failures</td><td>trials</td><td colspan=\"5\">lost "
          << p["failures"].value("lost", 0) << ", diverged " << p["failures"].value("diverged", 0)
          << ", errors " << p["failures"].value("errors", 0) << "</td></tr>\n";
  }
  out << "</tbody></table>\n";
  return out.str();
}

std::string GateSummaryHtml(const gate::GateReport& report) {
  std::ostringstream out;
  out << "<h2 class=\"" << (report.failed ? "fail" : "pass") << "\">"
      << (report.failed ? "Regression" : "Pass") << ": " << report.regressions
      << " accuracy row(s) failed, " << report.timing_regressions << " timing row(s) slower</h2>\n";
  out << "<p>baseline <code>" << HtmlEscape(report.baseline_name) << "</code>, current <code>"
      << HtmlEscape(report.current_name) << "</code>, " << (report.paired ? "paired" : "unpaired")
      << " comparison</p>\n";
  if (!report.warnings.empty()) {
    out << "<ul>";
    for (const auto& w : report.warnings) out << "<li>" << HtmlEscape(w) << "</li>";
    out << "</ul>\n";
  }
  out << "<table class=\"verdicts\"><thead><tr><th>point</th><th>metric</th><th>unit</th>"
         "<th>baseline</th><th>current</th><th>change</th><th>95% CI</th><th>verdict</th></tr>"
         "</thead><tbody>\n";
  for (const gate::GateRow& r : report.rows) {
    const std::string ci = std::isfinite(r.ci95_lo) ? "[" + Fmt(r.ci95_lo) + ", " + Fmt(r.ci95_hi) + "]" : "-";
    out << "<tr><td>" << HtmlEscape(r.point) << "</td><td>" << HtmlEscape(r.metric) << "</td><td>"
        << HtmlEscape(r.timing ? "ratio" : MetricUnit(r.metric)) << "</td><td class=\"num\">"
        << Fmt(r.baseline) << "</td><td class=\"num\">" << Fmt(r.current) << "</td><td class=\"num\">"
        << Fmt(r.change) << "</td><td class=\"num\">" << ci << "</td><td class=\""
        << (r.fails ? "fail" : "pass") << "\">" << HtmlEscape(gate::VerdictName(r.verdict)) << "</td></tr>\n";
  }
  out << "</tbody></table>\n";
  return out.str();
}

std::string ReportHtml(const std::string& title, const std::string& body_html,
                       const std::vector<Plot>& plots, const VendorScripts& vendor) {
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
      << HtmlEscape(title) << "</title>\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      << "<meta name=\"generator\" content=\"mcbench report\">\n<style>" << kStyle << "</style>\n"
      << "<script>" << ScriptSafe(vendor.vega) << "</script>\n"
      << "<script>" << ScriptSafe(vendor.vega_lite) << "</script>\n"
      << "<script>" << ScriptSafe(vendor.vega_embed) << "</script>\n</head>\n<body>\n<h1>"
      << HtmlEscape(title) << "</h1>\n" << body_html << "\n<h2>Plots</h2>\n";
  for (std::size_t i = 0; i < plots.size(); ++i) {
    const Plot& p = plots[i];
    out << "<figure class=\"plot\" id=\"plot-" << HtmlEscape(p.name) << "\" data-kind=\""
        << HtmlEscape(p.kind) << "\" data-marks=\"" << p.marks << "\"><figcaption>"
        << HtmlEscape(p.title) << "</figcaption><div class=\"view\"></div>\n"
        << "<script type=\"application/json\" class=\"spec\">" << JsonScriptSafe(p.spec_json)
        << "</script></figure>\n";
  }
  out << "<script>\nfor (const fig of document.querySelectorAll('figure.plot')) {\n"
         "  const spec = JSON.parse(fig.querySelector('script.spec').textContent);\n"
         "  vegaEmbed(fig.querySelector('.view'), spec, {actions: false, renderer: 'svg'})\n"
         "    .catch(e => { fig.querySelector('.view').textContent = 'plot failed: ' + e; "
         "console.error(e); });\n}\n</script>\n</body>\n</html>\n";
  return out.str();
}

}  // namespace mcb::report
