#pragma once
// Self-contained offline HTML reports (`mcbench report`, `mcbench gate --html`): the vendored
// Vega, Vega-Lite and Vega-Embed builds inlined, every plot's spec inlined as JSON and rendered
// with vegaEmbed, a summary table. Nothing is fetched from the network when the file is opened.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "mcb/core/input_error.h"
#include "mcb/gate/gate.h"
#include "mcb/report/plot.h"

namespace mcb::report {

struct VendorScripts {
  std::string vega, vega_lite, vega_embed;  // the .min.js texts
};
// Reads vega.min.js, vega-lite.min.js, vega-embed.min.js from `dir` (<exe dir>/web/vendor);
// the error names the missing file and how to get it (build the mcbench target).
Expected<VendorScripts> LoadVendorScripts(const std::filesystem::path& dir);

// The summary table of a result: one row per point and metric with mean, 95% CI, p50, p95,
// n and the metric's unit, then failures; HTML-escaped.
Expected<std::string> ResultSummaryHtml(std::string_view result_json, const std::string& display_name);
// The gate's verdict heading and table (as the Markdown report, in HTML).
std::string GateSummaryHtml(const gate::GateReport& report);

// The whole page. `body_html` goes above the plots.
std::string ReportHtml(const std::string& title, const std::string& body_html,
                       const std::vector<Plot>& plots, const VendorScripts& vendor);

std::string HtmlEscape(std::string_view text);

}  // namespace mcb::report
