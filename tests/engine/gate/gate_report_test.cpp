#include "mcb/gate/gate_report.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "engine/gate/gate_results.h"

namespace mcb::gate {
namespace {

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + what.size())) ++n;
  return n;
}

GateReport WorseReport() {
  const JobResult base = testing::RunResult(testing::RailSpec(7));
  // Every sensor's sigma ten times too large: every trial worse (gate_test.cpp).
  const JobResult worse = testing::RunResult(testing::RailSpec(7, R"(, "sigma_scale": 10)"));
  auto r = Compare(base, worse, CompareOptions{});
  EXPECT_TRUE(r.ok());
  GateReport report = r.ok() ? *r : GateReport{};
  report.baseline_name = "base <1>.json";
  report.current_name = "cur & co.json";
  return report;
}

TEST(GateReportOutput, MarkdownHasTheHeaderAndOneTableRowPerComparison) {
  const GateReport report = WorseReport();
  const std::string md = GateMarkdown(report);
  EXPECT_NE(md.find("## mcbench gate: ❌ FAIL"), std::string::npos) << md;
  EXPECT_NE(md.find("| point | metric | baseline | current | change | 95% CI | tolerance | verdict |"), std::string::npos);
  EXPECT_NE(md.find("❌ regressed"), std::string::npos);
  // header + separator + one line per row
  EXPECT_EQ(Count(md, "\n|"), static_cast<int>(report.rows.size()) + 2);
}

TEST(GateReportOutput, JsonParsesAndCarriesEveryRowAndTheVerdict) {
  const GateReport report = WorseReport();
  const auto doc = nlohmann::json::parse(GateJson(report));
  EXPECT_EQ(doc["verdict"], "regression");
  EXPECT_EQ(doc["exit_code"], 1);
  ASSERT_EQ(doc["rows"].size(), report.rows.size());
  bool found = false;
  for (const auto& row : doc["rows"])
    if (row["metric"] == "position_rmse") {
      found = true;
      EXPECT_EQ(row["verdict"], "regressed");
      EXPECT_EQ(row["method"], "paired");
      EXPECT_TRUE(row["ci95"][0].is_number());
      EXPECT_EQ(row["tolerance"], "5%");
    }
  EXPECT_TRUE(found);
}

TEST(GateReportOutput, JunitIsBalancedEscapedAndCountsFailures) {
  const GateReport report = WorseReport();
  const std::string x = GateJunit(report);
  int failing = 0;
  for (const auto& r : report.rows) failing += r.fails;
  ASSERT_GT(failing, 0);
  EXPECT_EQ(x.rfind("<?xml", 0), 0u);
  EXPECT_EQ(Count(x, "<testcase "), static_cast<int>(report.rows.size()));
  EXPECT_EQ(Count(x, "<failure "), failing);
  EXPECT_EQ(Count(x, "</failure>"), failing);
  EXPECT_EQ(Count(x, "<testsuite "), 1);
  EXPECT_EQ(Count(x, "</testsuite>"), 1);
  EXPECT_NE(x.find("failures=\"" + std::to_string(failing) + "\""), std::string::npos);
  // No raw markup characters leak from names or messages: every '<' opens a known element.
  for (auto pos = x.find('<'); pos != std::string::npos; pos = x.find('<', pos + 1)) {
    const std::string tag = x.substr(pos, 12);
    EXPECT_TRUE(tag.rfind("<?xml", 0) == 0 || tag.rfind("<testsuite", 0) == 0 || tag.rfind("</testsuite", 0) == 0 ||
                tag.rfind("<testcase", 0) == 0 || tag.rfind("</testcase", 0) == 0 || tag.rfind("<failure", 0) == 0 ||
                tag.rfind("</failure", 0) == 0 || tag.rfind("<skipped", 0) == 0 || tag.rfind("<system-out", 0) == 0 ||
                tag.rfind("</system-out", 0) == 0)
        << tag;
  }
}

TEST(GateReportOutput, PassingReportSaysPass) {
  const JobResult r = testing::RunResult(testing::RailSpec(7));
  auto report = Compare(r, r, CompareOptions{});
  ASSERT_TRUE(report.ok());
  EXPECT_NE(GateMarkdown(*report).find("✅ PASS"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(GateJson(*report))["verdict"], "pass");
  EXPECT_EQ(Count(GateJunit(*report), "<failure "), 0);
}

}  // namespace
}  // namespace mcb::gate
