// mcbench: Monte Carlo benchmarking of robot state estimators. One binary, subcommands.
#include <cstdio>
#include <cstring>
#include <string>

#include "cli_args.h"
#include "commands.h"
#include "mcb/core/printable.h"

namespace {

constexpr const char* kUsage =
    "usage: mcbench <command> [options]\n"
    "\n"
    "commands:\n"
    "  run SPEC.json [-o result.json] [--csv trials.csv] [--data ROOT] [--threads N]\n"
    "      [--shard K/N|auto] [--plugin-dir DIR]...  run a job locally (or shard K of N); summary table on stdout\n"
    "  trace SPEC.json --trial K [--point P] -o trace.csv\n"
    "                          per-step truth, estimate, covariance of one trial\n"
    "  merge PART.json... -o result.json\n"
    "                          join the shard results of one job\n"
    "  calibrate [--data ROOT] [-o models.json]\n"
    "                          fit the rail sensor and motion models; print a report\n"
    "  scenarios [--json]      list the bundled scenarios\n"
    "  filters [--json | --markdown] [--plugin-dir DIR]...\n"
    "                          list every estimator (built-in and plugins) and its parameters\n"
    "  gate --baseline B.json --current C.json [--tolerance M=5%]...  compare results; exit 1 on a regression\n"
    "  report RESULT.json [-o report.html]\n"
    "                          a self-contained offline HTML report with every plot\n"
    "  metrics [--json | --markdown]\n"
    "                          the metrics: unit, better direction, default gate tolerance\n"
    "  serve [--host H] [--port P] [--db PATH] [--token T] [--data ROOT] ...\n"
    "                          the HTTP service (`mcbench serve --help` for every option)\n"
    "  slurm SPEC.json --shards N -o result.json [--wait] [--dry-run] ...\n"
    "                          run a job on a Slurm cluster as a job array plus a merge job\n"
    "  worker --db PATH --job ID --report-fd FD\n"
    "                          runs one job of the service (serve starts it)\n"
    "\n"
    "exit codes: 0 success, 1 failure, 2 bad input (spec, arguments, data)\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace mcb::cli;
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0 ||
      std::strcmp(argv[1], "help") == 0) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? kExitBadInput : kExitOk;
  }
  const std::string command = argv[1];
  if (command == "run") return RunCommand(argc, argv, 2);
  if (command == "calibrate") return CalibrateCommand(argc, argv, 2);
  if (command == "scenarios") return ScenariosCommand(argc, argv, 2);
  if (command == "serve") return ServeCommand(argc, argv, 2);
  if (command == "worker") return WorkerCommand(argc, argv, 2);
  if (command == "trace") return TraceCommand(argc, argv, 2);
  if (command == "merge") return MergeCommand(argc, argv, 2);
  if (command == "gate") return GateCommand(argc, argv, 2);
  if (command == "filters") return FiltersCommand(argc, argv, 2);
  if (command == "metrics") return MetricsCommand(argc, argv, 2);
  if (command == "slurm") return SlurmCommand(argc, argv, 2);
  if (command == "report") return ReportCommand(argc, argv, 2);
  std::fprintf(stderr, "mcbench: unknown command '%s'\n\n%s", mcb::Printable(command).c_str(), kUsage);
  return kExitBadInput;
}
