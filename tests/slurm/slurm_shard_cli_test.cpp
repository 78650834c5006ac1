// The cluster-free CLI side: `mcbench run --shard auto` from each launcher's environment (and
// clear errors when it is missing or inconsistent), `mcbench merge` naming missing and
// duplicated shards, and `mcbench slurm --dry-run` printing the two scripts.
#include <gtest/gtest.h>

#include <cstdlib>

#include "support/cli_fixture.h"

namespace mcb::testing {
namespace {

constexpr const char* kSpec =
    R"({"version": 1, "name": "auto-shard", "scenario": "rail-sim",
        "filter": {"type": "ekf", "sensors": ["sonar1", "ir3", "ir4"]}, "trials": 12, "seed": 3})";

constexpr const char* kLauncherVars[] = {"SLURM_ARRAY_TASK_ID", "MCBENCH_SHARD_COUNT", "SLURM_PROCID",
                                         "SLURM_NTASKS", "OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE",
                                         "PMI_RANK", "PMI_SIZE"};

class ShardAutoTest : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    for (const char* v : kLauncherVars) ::unsetenv(v);
  }
  void TearDown() override {
    for (const char* v : kLauncherVars) ::unsetenv(v);
    CliTest::TearDown();
  }
  // Runs shard K/N of kSpec with the given environment; the part's path.
  std::filesystem::path RunPart(const std::string& name, const std::vector<std::pair<const char*, std::string>>& env) {
    for (const char* v : kLauncherVars) ::unsetenv(v);
    for (const auto& [k, v] : env) ::setenv(k, v.c_str(), 1);
    const auto part = dir_ / name;
    const CliResult r = Run("run " + Write("spec.json", kSpec).string() + " --shard auto --quiet -o " + part.string());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return part;
  }
};

TEST_F(ShardAutoTest, EachLauncherEnvironmentGivesItsShardAndTheMergeEqualsOneRun) {
  const auto spec = Write("spec.json", kSpec);
  ASSERT_EQ(Run("run " + spec.string() + " --quiet -o " + (dir_ / "whole.json").string()).exit_code, 0);
  const std::string whole = WithoutTiming(nlohmann::json::parse(Slurp(dir_ / "whole.json")));
  // Four shards, each from a different launcher: an array task, srun, Open MPI, PMI.
  const auto a = RunPart("a.json", {{"SLURM_ARRAY_TASK_ID", "0"}, {"MCBENCH_SHARD_COUNT", "4"},
                                    {"SLURM_PROCID", "0"}, {"SLURM_NTASKS", "1"}});
  const auto b = RunPart("b.json", {{"SLURM_PROCID", "1"}, {"SLURM_NTASKS", "4"}});
  // mpirun inside an sbatch script: the batch step's 0/1 yields to Open MPI's 2/4.
  const auto c = RunPart("c.json", {{"OMPI_COMM_WORLD_RANK", "2"}, {"OMPI_COMM_WORLD_SIZE", "4"},
                                    {"SLURM_PROCID", "0"}, {"SLURM_NTASKS", "1"}});
  const auto d = RunPart("d.json", {{"PMI_RANK", "3"}, {"PMI_SIZE", "4"}});
  EXPECT_EQ(nlohmann::json::parse(Slurp(b))["shard"]["index"], 1) << Slurp(b).substr(0, 300);
  const CliResult m = Run("merge " + a.string() + " " + b.string() + " " + c.string() + " " + d.string() +
                          " -o " + (dir_ / "merged.json").string());
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_EQ(WithoutTiming(nlohmann::json::parse(Slurp(dir_ / "merged.json"))), whole);
}

TEST_F(ShardAutoTest, MissingOrInconsistentEnvironmentIsAClearError) {
  const auto spec = Write("spec.json", kSpec);
  CliResult r = Run("run " + spec.string() + " --shard auto");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no launcher environment found"), std::string::npos) << r.err;
  ::setenv("SLURM_ARRAY_TASK_ID", "1", 1);
  r = Run("run " + spec.string() + " --shard auto");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("SLURM_ARRAY_TASK_ID is set but MCBENCH_SHARD_COUNT is not"), std::string::npos) << r.err;
  ::unsetenv("SLURM_ARRAY_TASK_ID");
  ::setenv("SLURM_PROCID", "1", 1);
  ::setenv("SLURM_NTASKS", "4", 1);
  ::setenv("PMI_RANK", "2", 1);
  ::setenv("PMI_SIZE", "4", 1);
  r = Run("run " + spec.string() + " --shard auto");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("inconsistent: SLURM_PROCID/SLURM_NTASKS give 1/4 but PMI_RANK/PMI_SIZE give 2/4"),
            std::string::npos) << r.err;
  ::setenv("PMI_RANK", "4", 1);
  r = Run("run " + spec.string() + " --shard auto");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("PMI_RANK=4 and PMI_SIZE=4 do not make a shard"), std::string::npos) << r.err;
}

TEST_F(ShardAutoTest, MergeNamesTheMissingAndTheDuplicatedShard) {
  const auto spec = Write("spec.json", kSpec);
  for (int k = 0; k < 3; ++k)
    ASSERT_EQ(Run("run " + spec.string() + " --quiet --shard " + std::to_string(k) + "/3 -o " +
                  (dir_ / ("p" + std::to_string(k) + ".json")).string()).exit_code, 0);
  const std::string p0 = (dir_ / "p0.json").string(), p2 = (dir_ / "p2.json").string();
  const CliResult r = Run("merge " + p0 + " " + p2 + " " + p2 + " -o " + (dir_ / "m.json").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("shard 1 of 3 is missing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("shard 2 is given 2 times (" + p2 + ", " + p2 + ")"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "m.json"));
}

TEST_F(ShardAutoTest, SlurmDryRunPrintsBothScriptsAndSubmitsNothing) {
  const auto spec = Write("spec.json", kSpec);
  const auto out = dir_ / "r.json";
  const CliResult r = Run("slurm " + spec.string() + " --shards 3 --partition debug --time 10:00 "
                          "--cpus-per-task 2 --sbatch-arg=--mem=1G --dry-run -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("#SBATCH --array=0-2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--shard \"$K/3\""), std::string::npos);
  EXPECT_NE(r.out.find("#SBATCH --partition=debug"), std::string::npos);
  EXPECT_NE(r.out.find("#SBATCH --time=10:00"), std::string::npos);
  EXPECT_NE(r.out.find("#SBATCH --cpus-per-task=2"), std::string::npos);
  EXPECT_NE(r.out.find("#SBATCH --mem=1G"), std::string::npos);
  EXPECT_NE(r.out.find(" merge "), std::string::npos);
  EXPECT_NE(r.out.find("--dependency=afterok:"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(out.string() + ".slurm"));
  // More shards than trials, and a bad spec, are refused before anything is written.
  EXPECT_EQ(Run("slurm " + spec.string() + " --shards 13 --dry-run -o " + out.string()).exit_code, 2);
  EXPECT_EQ(Run("slurm " + Write("bad.json", "{\"version\": 1}").string() + " --shards 2 -o " + out.string()).exit_code, 2);
}

}  // namespace
}  // namespace mcb::testing
