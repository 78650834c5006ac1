// What a newcomer hits on the command line (issue #11): one CSV column per name, --quiet
// quiet, a summary table with units and every point's full params, and the rail scenarios'
// recommended filter as the default.
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>
#include <sstream>

#include "support/cli_fixture.h"

namespace mcb {
namespace {

class NewcomerCli : public testing::CliTest {};

const char* kSweep = R"({"version": 1, "scenario": "rail-sim", "trials": 2, "seed": 1,
  "filter": {"type": "ekf"},
  "sweep": {"method": "grid", "parameters": {
    "filter.process_noise_horizon_s": {"values": [0.25, 0.5]},
    "filter.outlier_rule": {"values": ["irls", "modified_z"]}}}})";

TEST_F(NewcomerCli, TrialsCsvNamesEveryColumnOnce) {
  const auto spec = Write("spec.json", kSweep);
  const auto r = Run("run " + spec.string() + " --csv " + (dir_ / "t.csv").string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream csv(testing::Slurp(dir_ / "t.csv"));
  std::string header;
  std::getline(csv, header);
  std::set<std::string> names;
  std::istringstream cols(header);
  for (std::string c; std::getline(cols, c, ',');) EXPECT_TRUE(names.insert(c).second) << "twice: " << c;
  EXPECT_EQ(names.count("lost"), 1U);
  EXPECT_EQ(names.count("diverged"), 1U);
}

TEST_F(NewcomerCli, QuietPrintsNothingOnStdout) {
  const auto spec = Write("spec.json", kSweep);
  const auto r = Run("run " + spec.string() + " -o " + (dir_ / "r.json").string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(std::filesystem::exists(dir_ / "r.json"));
}

TEST_F(NewcomerCli, SummaryTableShowsUnitsAndEveryPointsFullParams) {
  const auto spec = Write("spec.json", kSweep);
  const auto r = Run("run " + spec.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("position_rmse (m)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("nees_in95 (fraction of steps)"), std::string::npos) << r.out;
  for (const char* params : {"filter.outlier_rule=\"irls\" filter.process_noise_horizon_s=0.25",
                             "filter.outlier_rule=\"modified_z\" filter.process_noise_horizon_s=0.5"})
    EXPECT_NE(r.out.find(params), std::string::npos) << params << "\n" << r.out;
}

TEST_F(NewcomerCli, RailScenariosRunWithoutAFilterUsingTheirRecommendedOne) {
  for (const char* scenario : {"rail-training1", "rail-test", "rail-sim"}) {
    const auto spec = Write("spec.json", std::string(R"({"version": 1, "scenario": ")") + scenario +
                                             R"(", "trials": 1, "seed": 1})");
    const auto r = Run("run " + spec.string() + " -o " + (dir_ / "r.json").string() + " --quiet");
    EXPECT_EQ(r.exit_code, 0) << scenario << ": " << r.err;
    EXPECT_EQ(r.err.find("recommends no filter"), std::string::npos) << r.err;
  }
}

TEST_F(NewcomerCli, MakeRunPrintsTheDashboardUrlFirst) {
  // `make -n` prints the recipe (echo lines included) without running anything.
  const std::string cmd = std::string("make -n -C ") + MCB_SOURCE_DIR + " run PORT=9123 BUILD_DIR=" +
                          MCB_BINARY_DIR + " > " + (dir_ / "make.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << testing::Slurp(dir_ / "make.txt");
  std::istringstream lines(testing::Slurp(dir_ / "make.txt"));
  std::string first_url;
  for (std::string line; std::getline(lines, line);)
    if (line.find("http://") != std::string::npos) {
      first_url = line;
      break;
    }
  EXPECT_NE(first_url.find("dashboard"), std::string::npos) << first_url;
  EXPECT_NE(first_url.find("http://127.0.0.1:9123/ "), std::string::npos) << first_url;
}

}  // namespace
}  // namespace mcb
