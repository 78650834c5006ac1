// `mcbench report` and `mcbench gate --html`: self-contained offline pages with every plot.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "mcb/report/result_plots.h"
#include "support/cli_fixture.h"

namespace mcb {
namespace {

using nlohmann::json;

class ReportCli : public testing::CliTest {
 protected:
  // The result of a small sweep, run by the CLI.
  std::filesystem::path Result(const std::string& name, const std::string& filter_extra = "") {
    const auto spec = Write(name + ".spec.json", R"({"version": 1, "name": "report-test", "scenario": "rail-sim",
        "trials": 3, "seed": 2, "filter": {"type": "ekf")" + filter_extra + R"(},
        "sweep": {"method": "grid", "parameters": {"filter.sigma_scale": {"values": [0.5, 1, 2]}}}})");
    const auto out = dir_ / (name + ".json");
    const auto r = Run("run " + spec.string() + " -o " + out.string() + " --quiet");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out;
  }
  // The default vendor dir, <dir of mcbench>/web/vendor, made by the build.
  static std::filesystem::path VendorDir() { return std::filesystem::path(MCB_BINARY_DIR) / "web" / "vendor"; }
};

void ExpectSelfContained(const std::string& html) {
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0U);
  EXPECT_FALSE(std::regex_search(html, std::regex(R"(<script[^>]*\bsrc\s*=)", std::regex::icase)));
  EXPECT_FALSE(std::regex_search(html, std::regex(R"(<link[^>]*\bhref\s*=)", std::regex::icase)));
  EXPECT_FALSE(std::regex_search(html, std::regex(R"(<(script|link|img|iframe)[^>]*https?://)", std::regex::icase)));
}

TEST_F(ReportCli, ReportInlinesTheVendoredVegaAndEveryPlotOfTheResult) {
  const auto result = Result("r");
  const auto r = Run("report " + result.string() + " -o " + (dir_ / "report.html").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = testing::Slurp(dir_ / "report.html");
  ExpectSelfContained(html);
  // The build's vendored scripts, inlined as they are (their "</" made script-safe).
  const std::string vega_lite = testing::Slurp(VendorDir() / "vega-lite.min.js");
  ASSERT_GT(vega_lite.size(), 10000U) << "the build did not copy web/vendor";
  EXPECT_NE(html.find(vega_lite.substr(0, 200)), std::string::npos);
  auto plots = report::ResultPlots(testing::Slurp(result), "r.json");
  ASSERT_TRUE(plots.ok());
  ASSERT_FALSE(plots->empty());
  for (const auto& p : *plots) {
    EXPECT_NE(html.find("id=\"plot-" + p.name + "\""), std::string::npos) << p.name;
    EXPECT_NE(html.find("data-marks=\"" + std::to_string(p.marks) + "\""), std::string::npos);
  }
  EXPECT_NE(html.find("<td>position_rmse</td><td>m</td>"), std::string::npos);
}

TEST_F(ReportCli, ReportOfSomethingElseOrWithoutVendorScriptsIsBadInput) {
  const auto bad = Write("bad.json", "{\"version\": 1}");
  auto r = Run("report " + bad.string() + " -o " + (dir_ / "x.html").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
  const auto result = Result("r");
  r = Run("report " + result.string() + " -o " + (dir_ / "x.html").string() + " --web-dir " + (dir_ / "none").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("vega.min.js"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "x.html"));
  EXPECT_EQ(Run("report").exit_code, 2);
}

TEST_F(ReportCli, GateHtmlHasTheVerdictTableAndThePairedPlot) {
  const auto baseline = Result("b");
  const auto current = Result("c", R"(, "gate_probability": 0.9)");
  const auto verdicts = dir_ / "v.json";
  const auto r = Run("gate --baseline " + baseline.string() + " --current " + current.string() + " --json " +
                     verdicts.string() + " --html " + (dir_ / "gate.html").string());
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  const std::string html = testing::Slurp(dir_ / "gate.html");
  ExpectSelfContained(html);
  EXPECT_NE(html.find("id=\"plot-paired\""), std::string::npos);
  EXPECT_NE(html.find("<th>verdict</th>"), std::string::npos);
  const json v = json::parse(testing::Slurp(verdicts));
  for (const auto& row : v["rows"]) {
    const std::string cell = "<td>" + row["metric"].get<std::string>() + "</td>";
    EXPECT_NE(html.find(cell), std::string::npos) << cell;
  }
  EXPECT_NE(html.find(r.exit_code == 1 ? "Regression" : "Pass"), std::string::npos);
}

}  // namespace
}  // namespace mcb
