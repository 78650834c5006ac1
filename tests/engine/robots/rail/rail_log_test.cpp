// The rail CSV reader: the recorded files, and every kind of bad file without a crash.
#include "mcb/robots/rail/rail_log.h"

#include <gtest/gtest.h>

#include "mcb/core/data_root.h"

namespace mcb {
namespace {

constexpr const char* kHeader =
    ",time,range,velocity_command,raw_ir1,raw_ir2,raw_ir3,raw_ir4,sonar1,sonar2\n";

TEST(RailLog, ReadsTheRecordedRuns) {
  auto root = DataRoot::Find("");
  ASSERT_TRUE(root.ok());
  auto t = ReadRailLog(root->dir() / "enmt482/rail/training1.csv", "training1.csv");
  ASSERT_TRUE(t.ok()) << Describe(t.error());
  EXPECT_EQ(t->size(), 4819u);
  EXPECT_TRUE(t->has_truth());
  auto test = ReadRailLog(root->dir() / "enmt482/rail/test.csv", "test.csv");
  ASSERT_TRUE(test.ok()) << Describe(test.error());
  EXPECT_FALSE(test->has_truth());
  EXPECT_EQ(test->of(RailSensor::kIr4).size(), test->size());
}

TEST(RailLog, NamesFileLineAndColumnOfANonNumber) {
  const std::string text = std::string(kHeader) + "0,0.1,0.5,0,1,1,1,1,0.5,0.5\n" +
                           "1,0.2,abc,0,1,1,1,1,0.5,0.5\n";
  auto log = ParseRailLog(text, "bad.csv");
  ASSERT_FALSE(log.ok());
  EXPECT_EQ(Describe(log.error()), "bad.csv:3: column 'range' is not a number: \"abc\"");
}

TEST(RailLog, ReportsAMissingColumn) {
  const std::string text = ",time,range,velocity_command,raw_ir1,raw_ir2,raw_ir3,raw_ir4,sonar1\n"
                           "0,0.1,0.5,0,1,1,1,1,0.5\n1,0.2,0.5,0,1,1,1,1,0.5\n";
  auto log = ParseRailLog(text, "short.csv");
  ASSERT_FALSE(log.ok());
  EXPECT_NE(log.error().message.find("sonar2"), std::string::npos) << Describe(log.error());
}

TEST(RailLog, RejectsTimeGoingBackwardsEmptyFilesAndMissingFiles) {
  const std::string text = std::string(kHeader) + "0,0.2,0.5,0,1,1,1,1,0.5,0.5\n" +
                           "1,0.1,0.5,0,1,1,1,1,0.5,0.5\n";
  auto back = ParseRailLog(text, "t.csv");
  ASSERT_FALSE(back.ok());
  EXPECT_EQ(back.error().where, "t.csv:3");
  EXPECT_FALSE(ParseRailLog("", "empty.csv").ok());
  EXPECT_FALSE(ParseRailLog(kHeader, "header-only.csv").ok());
  EXPECT_FALSE(ParseRailLog("garbage\n\x01\x02,,,\n", "junk.csv").ok());
  EXPECT_FALSE(ReadRailLog("/nonexistent/rail.csv", "rail.csv").ok());
}

}  // namespace
}  // namespace mcb
