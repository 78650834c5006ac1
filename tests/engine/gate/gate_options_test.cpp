#include "mcb/gate/gate_options.h"

#include <gtest/gtest.h>

namespace mcb::gate {
namespace {

TEST(GateTolerance, ParsesPercentAsRelativeAndNumbersAsAbsolute) {
  auto rel = ParseTolerance("5%");
  ASSERT_TRUE(rel.ok());
  EXPECT_TRUE(rel->relative);
  EXPECT_DOUBLE_EQ(rel->value, 0.05);
  auto abs = ParseTolerance("0.002");
  ASSERT_TRUE(abs.ok());
  EXPECT_FALSE(abs->relative);
  EXPECT_DOUBLE_EQ(abs->value, 0.002);
  EXPECT_DOUBLE_EQ(rel->Absolute(2.0), 0.1);
  EXPECT_DOUBLE_EQ(abs->Absolute(2.0), 0.002);
  EXPECT_EQ(rel->ToString(), "5%");
}

TEST(GateTolerance, RejectsMalformedNegativeAndNonFiniteValuesNamingTheText) {
  for (const char* bad : {"", "%", "abc", "-1", "5%%", "1e999", "nan", "5 %", "0.1x"}) {
    auto t = ParseTolerance(bad);
    ASSERT_FALSE(t.ok()) << bad;
    EXPECT_NE(t.error().message.find(std::string("\"") + bad + "\""), std::string::npos) << t.error().message;
  }
}

TEST(GateTolerance, OptionSetsTheMetricAndRejectsUnknownMetricsWithASuggestion) {
  GateOptions o = DefaultGateOptions();
  EXPECT_FALSE(ApplyToleranceOption("position_rmse=0.002", &o).has_value());
  EXPECT_FALSE(o.Find("position_rmse")->tolerance.relative);
  EXPECT_DOUBLE_EQ(o.Find("position_rmse")->tolerance.value, 0.002);
  auto unknown = ApplyToleranceOption("position_rmsee=5%", &o);
  ASSERT_TRUE(unknown.has_value());
  EXPECT_NE(unknown->message.find("did you mean \"position_rmse\""), std::string::npos) << unknown->message;
  EXPECT_TRUE(ApplyToleranceOption("position_rmse", &o).has_value());
  EXPECT_TRUE(ApplyToleranceOption("=5%", &o).has_value());
  EXPECT_TRUE(ApplyToleranceOption("lost=five", &o).has_value());
}

TEST(GateDefaults, DirectionsFollowTheMetricMeaning) {
  const GateOptions o = DefaultGateOptions();
  EXPECT_EQ(o.Find("position_rmse")->direction, Direction::kLowerIsBetter);
  EXPECT_EQ(o.Find("lost")->direction, Direction::kLowerIsBetter);
  EXPECT_EQ(o.Find("nees_mean")->direction, Direction::kCloserToOneIsBetter);
  EXPECT_EQ(o.Find("nees_in95")->direction, Direction::kHigherIsBetter);
  EXPECT_EQ(o.Find("trials_per_s")->direction, Direction::kHigherIsBetter);
  EXPECT_TRUE(o.Find("particle_steps_per_s")->timing);
  EXPECT_FALSE(o.fail_on_timing);
}

TEST(GateFile, AppliesTolerancesIgnoreAndFailOnTiming) {
  GateOptions o = DefaultGateOptions();
  auto err = ApplyGateFile(R"({"version": 1, "tolerances": {"position_rmse": "3%", "lost": 0.05},
                               "ignore": ["converged_step"], "fail_on_timing": true})",
                           "gate.json", &o);
  ASSERT_FALSE(err.has_value()) << Describe(*err);
  EXPECT_DOUBLE_EQ(o.Find("position_rmse")->tolerance.value, 0.03);
  EXPECT_DOUBLE_EQ(o.Find("lost")->tolerance.value, 0.05);
  EXPECT_EQ(o.ignore.count("converged_step"), 1u);
  EXPECT_TRUE(o.fail_on_timing);
}

TEST(GateFile, RejectsUnknownFieldsMetricsAndBadTolerancesByName) {
  GateOptions o = DefaultGateOptions();
  auto unknown_field = ApplyGateFile(R"({"version": 1, "tolerance": {}})", "gate.json", &o);
  ASSERT_TRUE(unknown_field.has_value());
  EXPECT_NE(Describe(*unknown_field).find("gate.json"), std::string::npos);
  EXPECT_NE(Describe(*unknown_field).find("tolerance"), std::string::npos);
  auto bad_metric = ApplyGateFile(R"({"version": 1, "tolerances": {"rmse": "5%"}})", "gate.json", &o);
  ASSERT_TRUE(bad_metric.has_value());
  EXPECT_NE(bad_metric->message.find("unknown metric \"rmse\""), std::string::npos) << bad_metric->message;
  auto bad_value = ApplyGateFile(R"({"version": 1, "tolerances": {"lost": "-2%"}})", "gate.json", &o);
  ASSERT_TRUE(bad_value.has_value());
  EXPECT_NE(bad_value->message.find("lost"), std::string::npos);
  EXPECT_TRUE(ApplyGateFile("not json", "gate.json", &o).has_value());
  EXPECT_TRUE(ApplyGateFile(R"({"tolerances": {}})", "gate.json", &o).has_value());  // version required
  EXPECT_DOUBLE_EQ(o.Find("lost")->tolerance.value, 0.02);  // failed files change nothing
}

}  // namespace
}  // namespace mcb::gate
