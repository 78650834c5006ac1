#pragma once
// A real one-node Slurm cluster for one test (tests/slurm/slurm_cluster.sh): started in a
// fresh directory with its own munge key, socket and ports, so tests under `ctest -j2` each
// have their own; SLURM_CONF is set in this process (children, the mcbench binary and the
// Slurm commands, inherit it). Stopped, and its directory removed, on destruction.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "support/cli_runner.h"

namespace mcb::testing {

class SlurmCluster {
 public:
  // A start that fails is tried once more in a new directory: the script picks its ports by
  // binding and releasing them, so a test starting beside it under `ctest -j2` can take one in
  // between (and a loaded machine has made slurmd fail at start once). Both attempts' logs are
  // kept in start_log(); a cluster that fails twice fails the test.
  SlurmCluster() {
    for (int attempt = 0; attempt < 2 && !started_; ++attempt) {
      if (!dir_.empty()) {
        failed_starts_ += "--- attempt " + std::to_string(attempt) + " in " + dir_.string() + "\n" +
                          Slurp(dir_ / "start.log");
        std::fprintf(stderr, "Slurm cluster start failed, trying again:\n%s", failed_starts_.c_str());
        std::filesystem::remove_all(dir_);
        dir_.clear();
      }
      // Short: slurmd's spool sockets (SPOOL/NODE_JOB.STEP) must fit a 108-byte Unix socket path.
      char pattern[] = "/tmp/mcbslurm.XXXXXX";
      if (::mkdtemp(pattern) == nullptr) return;
      dir_ = pattern;
      const std::string cmd = Script() + " start " + dir_.string() + " >" +
                              (dir_ / "start.log").string() + " 2>&1";
      started_ = std::system(cmd.c_str()) == 0;
    }
    if (started_) ::setenv("SLURM_CONF", (dir_ / "slurm.conf").c_str(), 1);
  }
  ~SlurmCluster() {
    const std::string cmd = Script() + " stop " + dir_.string() + " >/dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) ADD_FAILURE() << "stopping the Slurm cluster failed";
    ::unsetenv("SLURM_CONF");
    std::filesystem::remove_all(dir_);
  }
  SlurmCluster(const SlurmCluster&) = delete;
  SlurmCluster& operator=(const SlurmCluster&) = delete;

  bool started() const { return started_; }
  // What start printed (the daemons' last log lines when it failed).
  std::string start_log() const { return failed_starts_ + Slurp(dir_ / "start.log"); }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  static std::string Script() { return std::string(MCB_SOURCE_DIR) + "/tests/slurm/slurm_cluster.sh"; }
  std::filesystem::path dir_;
  std::string failed_starts_;  // the logs of a failed first attempt
  bool started_ = false;
};

// Runs a shell command line; its stdout (trimmed) and exit code.
inline std::pair<int, std::string> Shell(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return {-1, ""};
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace mcb::testing
