// The offline HTML report and the gate comparison plot on real results.
#include "mcb/report/report_html.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "engine/gate/gate_results.h"
#include "engine/report/plot_checks.h"
#include "mcb/gate/gate.h"
#include "mcb/report/compare_plots.h"
#include "mcb/report/result_plots.h"
#include "mcb/runner/result_json.h"

namespace mcb {
namespace {

using nlohmann::json;

report::VendorScripts FakeVendor() {
  // Stand-ins with the one hazard real builds have: "</script>" inside a string.
  return {"var vega='</script>';", "var vegaLite=1;", "function vegaEmbed(){}"};
}

TEST(ReportHtml, IsSelfContainedAndEmbedsEveryPlotSpec) {
  const std::string& result = testing::ResultText(testing::RailSpec(
      6, "", R"(, "sweep": {"method": "grid", "parameters": {"filter.sigma_scale": {"values": [0.5, 2]}}})", 3));
  auto plots = report::ResultPlots(result, "r.json");
  ASSERT_TRUE(plots.ok());
  auto summary = report::ResultSummaryHtml(result, "r.json");
  ASSERT_TRUE(summary.ok());
  const std::string html = report::ReportHtml("gate-test <report>", *summary, *plots, FakeVendor());
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0U);
  EXPECT_NE(html.find("<title>gate-test &lt;report&gt;</title>"), std::string::npos);
  // Nothing is loaded from elsewhere: no src= or href= at all, no http(s) script or link.
  EXPECT_FALSE(std::regex_search(html, std::regex(R"(<script[^>]*\bsrc=)")));
  EXPECT_FALSE(std::regex_search(html, std::regex(R"(<link[^>]*\bhref=)")));
  // The vendored scripts are inlined, with "</script" made harmless.
  EXPECT_NE(html.find("var vega='<\\/script>';"), std::string::npos);
  // Every spec is in the page and parses back to the plot's spec.
  std::size_t found = 0;
  for (const auto& p : *plots) {
    const std::string id = "id=\"plot-" + p.name + "\"";
    const auto at = html.find(id);
    ASSERT_NE(at, std::string::npos) << p.name;
    const auto open = html.find("class=\"spec\">", at) + 13;
    const auto close = html.find("</script>", open);
    EXPECT_EQ(json::parse(html.substr(open, close - open)), json::parse(p.spec_json)) << p.name;
    ++found;
  }
  EXPECT_EQ(found, plots->size());
  // The summary table: metric rows with units and intervals.
  EXPECT_NE(html.find("<td>position_rmse</td><td>m</td>"), std::string::npos);
  EXPECT_NE(html.find("filter.sigma_scale=0.5"), std::string::npos);
}

TEST(ReportHtml, MissingVendorScriptsAreAnErrorNamingTheFileAndTheFix) {
  auto v = report::LoadVendorScripts("/nonexistent/web/vendor");
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.error().where, "/nonexistent/web/vendor/vega.min.js");
  EXPECT_NE(v.error().message.find("--target mcbench"), std::string::npos);
}

TEST(ComparePlots, PairedPlotHasOnePointPerAccuracyRowAndTheGateTableTheVerdicts) {
  const std::string sweep = R"(, "sweep": {"method": "grid", "parameters": {"filter.sigma_scale": {"values": [1, 3]}}})";
  auto baseline = ResultFromJson(testing::ResultText(testing::RailSpec(8, "", sweep, 5)), "b.json");
  auto current = ResultFromJson(testing::ResultText(testing::RailSpec(8, ", \"gate_probability\": 0.9", sweep, 5)), "c.json");
  ASSERT_TRUE(baseline.ok() && current.ok());
  auto gate_report = gate::Compare(*baseline, *current, gate::CompareOptions{});
  ASSERT_TRUE(gate_report.ok());
  std::size_t accuracy = 0;
  for (const auto& r : gate_report->rows)
    if (!r.timing && std::isfinite(r.baseline) && std::isfinite(r.current) && r.baseline != 0) ++accuracy;
  const auto plots = report::ComparePlots(*gate_report);
  ASSERT_EQ(plots.size(), 1U);
  testing::ExpectWellFormed(plots[0]);
  EXPECT_EQ(plots[0].kind, "paired");
  EXPECT_EQ(plots[0].marks, accuracy);
  const json rows = *testing::PrimaryRows(json::parse(plots[0].spec_json));
  for (const json& r : rows) {
    const double expected = (r["current"].get<double>() / r["baseline"].get<double>() - 1) * 100;
    EXPECT_NEAR(r["change_pct"].get<double>(), expected * (r["baseline"].get<double>() < 0 ? -1 : 1), 1e-9);
  }
  const std::string table = report::GateSummaryHtml(*gate_report);
  EXPECT_NE(table.find("<th>verdict</th>"), std::string::npos);
  EXPECT_NE(table.find("filter.sigma_scale=3"), std::string::npos);
}

}  // namespace
}  // namespace mcb
