// Placeholder until the rail calibration lands.
#include <cstdio>

#include "cli_args.h"
#include "commands.h"

namespace mcb::cli {

int CalibrateCommand(int, char**, int) {
  std::fprintf(stderr, "mcbench calibrate: not available in this build yet\n");
  return kExitFailure;
}

}  // namespace mcb::cli
