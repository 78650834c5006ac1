#pragma once
// One function per `mcbench` subcommand; argv[first..) are its arguments. Each returns the
// process exit code (cli_args.h) and prints its own errors to stderr.
#include <filesystem>
#include <string>

namespace mcb::cli {

int RunCommand(int argc, char** argv, int first);        // cli_run.cpp
int CalibrateCommand(int argc, char** argv, int first);  // cli_calibrate.cpp
int ScenariosCommand(int argc, char** argv, int first);  // cli_scenarios.cpp
int ServeCommand(int argc, char** argv, int first);      // cli_serve.cpp
int WorkerCommand(int argc, char** argv, int first);     // cli_worker.cpp (started by serve)
int TraceCommand(int argc, char** argv, int first);      // cli_trace.cpp
int MergeCommand(int argc, char** argv, int first);      // cli_merge.cpp
int GateCommand(int argc, char** argv, int first);       // cli_gate.cpp
int FiltersCommand(int argc, char** argv, int first);    // cli_filters.cpp
int MetricsCommand(int argc, char** argv, int first);    // cli_metrics.cpp
int SlurmCommand(int argc, char** argv, int first);      // cli_slurm.cpp
int ReportCommand(int argc, char** argv, int first);     // cli_report.cpp

class Args;
// `mcbench calibrate --robot planar`: the planar run's fitted values (cli_planar_report.cpp).
int PlanarCalibrateReport(const Args& args);
int MrclamCalibrateReport(const Args& args);

// <web dir>/vendor: --web-dir's, else web/ beside the mcbench binary (cli_report.cpp).
std::filesystem::path VendorDir(const std::string& web_dir_flag);

}  // namespace mcb::cli
