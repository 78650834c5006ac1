// `mcbench trace SPEC.json --trial K [--point P] -o trace.csv [--data ROOT]`
#include <cstdio>

#include "cli_args.h"
#include "cli_common.h"
#include "commands.h"
#include "mcb/runner/trace.h"

namespace mcb::cli {

int TraceCommand(int argc, char** argv, int first) {
  std::string error;
  auto args = Args::Parse(argc, argv, first, {{"trial"}, {"point"}, {"output", 'o'}, {"data"}, {kPluginDirOption}}, &error);
  if (!args || args->positionals().size() != 1 || !args->Has("trial") || !args->Has("output")) {
    std::fprintf(stderr, "mcbench trace: %s\nusage: mcbench trace SPEC.json --trial K [--point P] "
                         "-o trace.csv [--data ROOT] [--plugin-dir DIR]...\n",
                 !args ? Printable(error).c_str()
                       : args->positionals().size() != 1 ? "expected exactly one SPEC.json"
                                                         : "--trial and -o are required");
    return kExitBadInput;
  }
  auto trial = ParseIntOption("trial", args->Get("trial"), 0, (1LL << 62), &error);
  auto point = trial ? ParseIntOption("point", args->Get("point", "0"), 0, (1LL << 62), &error) : std::nullopt;
  auto filters = point ? LoadFilters(args->GetAll(kPluginDirOption), &error) : std::nullopt;
  auto plan = filters ? LoadPlan(args->positionals()[0], args->Get("data"), *filters, &error)
                      : std::nullopt;
  if (!plan) {
    PrintError("trace", error);
    return kExitBadInput;
  }
  auto csv = TraceTrial(*plan, static_cast<std::size_t>(*point), static_cast<std::uint64_t>(*trial));
  if (!csv.ok()) {
    PrintError("trace", Describe(csv.error()));
    return kExitBadInput;
  }
  if (!WriteFileAtomic(args->Get("output"), *csv, &error)) {
    PrintError("trace", error);
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace mcb::cli
