// `mcbench slurm` on a real one-node Slurm cluster (slurm_cluster.h): the shards of a job run
// as an array task each, a merge job joins them, and the result is the one `mcbench run`
// gives; a task killed with scancel is resubmitted (that index only) and changes nothing.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <regex>
#include <thread>

#include "slurm/slurm_cluster.h"
#include "support/cli_fixture.h"

namespace mcb::testing {
namespace {

// A rail-sim job of a few seconds (simulated runs: no recorded-log parsing per task).
constexpr const char* kSpec =
    R"({"version": 1, "name": "slurm-cli", "scenario": "rail-sim",
        "filter": {"type": "ekf", "sensors": ["sonar1", "ir3", "ir4"]}, "trials": 240, "seed": 11})";

class SlurmCliTest : public CliTest {
 protected:
  std::string LocalResult(const std::filesystem::path& spec) {
    const auto local = dir_ / "local.json";
    const CliResult r = Run("run " + spec.string() + " -o " + local.string() + " --quiet");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return WithoutTiming(nlohmann::json::parse(Slurp(local)));
  }
};

TEST_F(SlurmCliTest, ThreeShardsOnSlurmGiveTheResultOfOneLocalRun) {
  SlurmCluster cluster;
  ASSERT_TRUE(cluster.started()) << cluster.start_log();
  const auto spec = Write("spec.json", kSpec);
  const auto out = dir_ / "result.json";
  const CliResult r = Run("slurm " + spec.string() + " --shards 3 --wait --poll 1 -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("3 shard tasks"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("shards 3/3 done"), std::string::npos) << r.err;
  // One task per shard ran, each with its own shard of the trials, and the merge job wrote the result.
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(std::filesystem::exists(out.string() + ".slurm/shards/shard-" + std::to_string(k) + ".json"));
  const std::string merged = WithoutTiming(nlohmann::json::parse(Slurp(out)));
  EXPECT_EQ(merged, LocalResult(spec));
  EXPECT_EQ(nlohmann::json::parse(Slurp(out))["points"][0]["trials"], 240);
}

TEST_F(SlurmCliTest, TaskKilledWithScancelIsResubmittedAndTheResultIsUnchanged) {
  SlurmCluster cluster;
  ASSERT_TRUE(cluster.started()) << cluster.start_log();
  const auto spec = Write("spec.json", kSpec);
  const auto out = dir_ / "result.json";
  const auto out_log = dir_ / "slurm.out", err_log = dir_ / "slurm.err";
  const pid_t pid = fork();
  if (pid == 0) {
    const int o = open(out_log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(err_log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(o, 1);
    dup2(e, 2);
    const std::string exe = std::string(MCB_BINARY_DIR) + "/mcbench";
    execl(exe.c_str(), exe.c_str(), "slurm", spec.c_str(), "--shards", "3", "--wait", "--poll", "1",
          "-o", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GT(pid, 0);
  // "array job 12: 3 shard tasks ..." comes first; kill task 1 as soon as it is known.
  std::smatch m;
  std::string text;
  const std::regex array_line("array job ([0-9]+):");
  for (int i = 0; i < 300 && !std::regex_search(text, m, array_line); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    text = Slurp(out_log);
  }
  ASSERT_TRUE(std::regex_search(text, m, array_line)) << text << Slurp(err_log);
  const std::string task = m[1].str() + "_1";
  const auto [rc, ignored] = Shell("scancel " + task);
  EXPECT_EQ(rc, 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  const std::string err = Slurp(err_log);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << Slurp(out_log) << err;
  // A task cancelled while still pending may be forgotten by Slurm at once: "gone".
  EXPECT_TRUE(std::regex_search(err, std::regex("shard 1 \\(job " + task +
                                                "\\) (cancelled|gone) without a result; resubmitted as job [0-9]+_1")))
      << err;
  EXPECT_NE(err.find("(attempt 2 of 3)"), std::string::npos) << err;
  EXPECT_EQ(WithoutTiming(nlohmann::json::parse(Slurp(out))), LocalResult(spec));
}

}  // namespace
}  // namespace mcb::testing
