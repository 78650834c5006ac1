#pragma once
// Runs the built `mcbench` binary as a user's shell would, capturing exit code and output.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace mcb::testing {

struct CliResult {
  int exit_code = -1;
  std::string out, err;
};

inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `mcbench ARGS` with stdin closed; stdout and stderr go through files in `scratch_dir`.
inline CliResult RunMcbench(const std::string& args, const std::filesystem::path& scratch_dir) {
  const auto out = scratch_dir / "stdout", err = scratch_dir / "stderr";
  const std::string cmd = std::string(MCB_BINARY_DIR) + "/mcbench " + args + " >" + out.string() +
                          " 2>" + err.string() + " </dev/null";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(out), Slurp(err)};
}

}  // namespace mcb::testing
