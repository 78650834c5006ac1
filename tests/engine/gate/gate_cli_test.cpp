// `mcbench gate` end to end: real result files, exit codes, outputs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>

#include "engine/gate/gate_results.h"
#include "support/cli_runner.h"

namespace mcb {
namespace {

namespace fs = std::filesystem;

using testing::CliResult;
using testing::Slurp;

class GateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mcb_gate_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    Write("base.json", testing::ResultText(testing::RailSpec(7)));
    // Every sensor's sigma ten times too large: every trial worse (gate_test.cpp).
    Write("worse.json", testing::ResultText(testing::RailSpec(7, R"(, "sigma_scale": 10)")));
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::string P(const std::string& name) const { return (dir_ / name).string(); }
  CliResult Run(const std::string& args) { return testing::RunMcbench("gate " + args, dir_); }
  fs::path dir_;
};

TEST_F(GateCli, IdenticalResultsExitZeroAndWriteJsonAndJunit) {
  const CliResult r = Run("--baseline " + P("base.json") + " --current " + P("base.json") + " --json " + P("v.json") +
                          " --junit " + P("j.xml") + " --strict");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("✅ PASS"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(Slurp(P("v.json")))["verdict"], "pass");
  EXPECT_NE(Slurp(P("j.xml")).find("<testsuite name=\"mcbench gate\""), std::string::npos);
}

TEST_F(GateCli, AWorseFilterExitsOneWithTheRegressionInTheTable) {
  const CliResult r = Run("--baseline " + P("base.json") + " --current " + P("worse.json"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("| position_rmse |"), std::string::npos);
  EXPECT_NE(r.out.find("❌ regressed"), std::string::npos);
  // A generous command-line tolerance lets it through.
  std::string loose_args;
  for (const char* m : {"position_rmse", "position_mae", "position_p95", "position_max", "converged_step", "efficiency"})
    loose_args += std::string(" --tolerance ") + m + "=1e6%";
  for (const char* m : {"nees_mean", "nees_in95", "nis_mean", "lost", "nees_converged_mean"}) loose_args += std::string(" --tolerance=") + m + "=1e6";
  const CliResult loose = Run("--baseline " + P("base.json") + " --current " + P("worse.json") + loose_args);
  EXPECT_EQ(loose.exit_code, 0) << loose.out;
}

TEST_F(GateCli, BadInputExitsTwoWithAOneLineMessage) {
  CliResult r = Run("--baseline " + P("nope.json") + " --current " + P("base.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nope.json"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  Write("not_result.json", R"({"hello": 1})");
  r = Run("--baseline " + P("not_result.json") + " --current " + P("base.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not an mcbench result"), std::string::npos) << r.err;
  r = Run("--baseline " + P("base.json") + " --current " + P("base.json") + " --tolerance position_rmse=5x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("5x"), std::string::npos) << r.err;
  r = Run("--baseline " + P("base.json"));
  EXPECT_EQ(r.exit_code, 2);
  Write("gate.json", R"({"version": 1, "tolerances": {"position_rmse": true}})");
  r = Run("--baseline " + P("base.json") + " --current " + P("base.json") + " --gate-file " + P("gate.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("gate.json"), std::string::npos) << r.err;
}

TEST_F(GateCli, TheBundledGateFileParses) {
  const CliResult r = Run("--baseline " + P("base.json") + " --current " + P("base.json") + " --gate-file " +
                          std::string(MCB_SOURCE_DIR) + "/bench/gate_tolerances.json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

}  // namespace
}  // namespace mcb
