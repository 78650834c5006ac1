// Hostile or broken specs (issue 13): numbers beyond the double range, wrong error pointers,
// unvalidated base values of swept fields, data-file errors, paths with a NUL. Each failed before
// its fix (a crash, a wrong pointer, or a job that ran).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "mcb/runner/job_spec.h"
#include "support/plan_fixture.h"

namespace mcb {
namespace {
namespace fs = std::filesystem;

class SpecInputTest : public testing::PlanFixture {
 protected:
  InputError Fails(const std::string& spec) {
    auto plan = TryPlan(spec);
    EXPECT_FALSE(plan.ok()) << spec;
    return plan.ok() ? InputError{} : plan.error();
  }
};

constexpr const char* kRail = R"("scenario": "rail-training1", "filter": {"type": "ekf"})";

TEST_F(SpecInputTest, NumberBeyondTheDoubleRangeIsAnInputErrorAtItsField) {
  // nlohmann throws out_of_range (406) for these, which PlanJob did not catch: the CLI aborted
  // and the service answered 500.
  for (const char* number : {"1e309", "-1e309", "1e99999"}) {
    const InputError e =
        Fails(std::string(R"({"version": 1, "scenario": "rail-sim", "trials": )") + number + "}");
    EXPECT_EQ(e.where, "/trials") << number;
    EXPECT_EQ(e.code, "invalid_spec");
    EXPECT_NE(e.message.find("range of a double"), std::string::npos) << e.message;
  }
  const InputError nested = Fails(std::string(R"({"version": 1, )") + kRail +
                                  R"(, "sweep": {"method": "grid", "parameters": {"filter.sigma_scale": )"
                                  R"({"values": [1, 2e400]}}}})");
  EXPECT_EQ(nested.where, "/sweep/parameters/filter.sigma_scale/values/1");
}

TEST_F(SpecInputTest, BadValueInAListPointIsReportedAtThatPoint) {
  const InputError e = Fails(std::string(R"({"version": 1, )") + kRail +
                             R"(, "sweep": {"method": "list", "points": [{"filter.sigma_scale": 2},)"
                             R"( {"filter.sigma_scale": -5}]}})");
  EXPECT_EQ(e.where, "/sweep/points/1/filter.sigma_scale") << e.message;
  EXPECT_NE(e.message.find("-5"), std::string::npos) << e.message;
}

TEST_F(SpecInputTest, BadOatCenterIsReportedAtTheCenter) {
  const InputError e = Fails(std::string(R"({"version": 1, )") + kRail +
                             R"(, "sweep": {"method": "oat", "center": {"filter.sigma_scale": -1},)"
                             R"( "parameters": {"filter.sigma_scale": {"values": [1, 2]}}}})");
  EXPECT_EQ(e.where, "/sweep/center/filter.sigma_scale") << e.message;
  // A bad varied value is still the parameter's.
  const InputError v = Fails(std::string(R"({"version": 1, )") + kRail +
                             R"(, "sweep": {"method": "oat", "center": {"filter.sigma_scale": 1},)"
                             R"( "parameters": {"filter.sigma_scale": {"values": [1, -2]}}}})");
  EXPECT_EQ(v.where, "/sweep/parameters/filter.sigma_scale") << v.message;
}

TEST_F(SpecInputTest, SweptFieldsBaseValueIsValidated) {
  const InputError e = Fails(
      R"({"version": 1, "scenario": "rail-training1", "filter": {"type": "ekf", "sigma_scale": "abc"},)"
      R"( "sweep": {"method": "grid", "parameters": {"filter.sigma_scale": {"values": [1, 2]}}}})");
  EXPECT_EQ(e.where, "/filter/sigma_scale") << e.message;
}

TEST_F(SpecInputTest, PathWithANulIsRefused) {
  const std::string spec =
      R"({"version": 1, "filter": {"type": "ekf"}, "scenario": {"robot": "rail", "source": )"
      R"({"type": "recorded", "run": "enmt482/rail/training1.csv\u0000.txt"}}})";
  const InputError e = Fails(spec);
  EXPECT_EQ(e.where, "/scenario/source/run");
  EXPECT_NE(e.message.find("NUL"), std::string::npos) << e.message;
}

// A data root of our own, with a broken rail log in it.
class DataFileErrorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mcb_spec_input_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                        "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "bad.csv") << ",time,range,velocity_command,raw_ir1,raw_ir2,raw_ir3,raw_ir4,sonar1,sonar2\n"
                                       "0,0.0,1.0,0.0,1,1,1,1,1,1\n"
                                       "1,abc,1.0,0.0,1,1,1,1,1,1\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(DataFileErrorTest, ErrorInAFileIsReportedAtTheFieldThatNamedItWithFileAndLineInTheMessage) {
  auto catalog = ScenarioCatalog::Load(ScenarioCatalog::DefaultDir());
  ASSERT_TRUE(catalog.ok());
  const DataRoot root(dir_);
  const std::string spec =
      R"({"version": 1, "filter": {"type": "ekf"}, "scenario": {"robot": "rail", "source": )"
      R"({"type": "recorded", "run": "bad.csv", "calibration": "bad.csv", "motion_training": "bad.csv"}}})";
  auto plan = PlanJob(spec, root, *catalog, JobLimits{});
  ASSERT_FALSE(plan.ok());
  const InputError& e = plan.error();
  EXPECT_EQ(e.where.rfind("/scenario/source/", 0), 0u) << e.where << ": " << e.message;
  EXPECT_EQ(e.message.rfind("bad.csv:3", 0), 0u) << e.message;
  EXPECT_EQ(e.code, "bad_data");
}

}  // namespace
}  // namespace mcb
