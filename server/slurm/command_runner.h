#pragma once
// Runs an external program (sbatch, sacct, scontrol, scancel...) without a shell and captures
// what it prints. The argument vector is passed to execvp as it is, so no quoting is needed.
#include <string>
#include <vector>

namespace mcb::slurm {

struct CommandOutput {
  int exit_code = -1;  // 127: the program could not be started; -1: killed by a signal
  std::string out, err;
  bool ok() const { return exit_code == 0; }
  // "sbatch: error: ..." or "exit status 1": what to show when the command failed.
  std::string Describe(const std::vector<std::string>& argv) const;
};

// Standard input is /dev/null. Blocks until the program exits.
CommandOutput RunProgram(const std::vector<std::string>& argv);

}  // namespace mcb::slurm
