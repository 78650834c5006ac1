// `mcbench trace SPEC.json --trial K [--point P] -o trace.csv [--map map.pgm] [--data ROOT]`
// --map: the map the trial built (grid-mapping) as the map_server pair, map.pgm and map.yaml
// beside it (runner/trial_map.h).
#include <cstdio>
#include <filesystem>

#include "cli_args.h"
#include "cli_common.h"
#include "commands.h"
#include "mcb/runner/trace.h"
#include "mcb/runner/trial_map.h"

namespace mcb::cli {

int TraceCommand(int argc, char** argv, int first) {
  std::string error;
  auto args = Args::Parse(argc, argv, first, {{"trial"}, {"point"}, {"output", 'o'}, {"map"}, {"data"}, {kPluginDirOption}}, &error);
  if (!args || args->positionals().size() != 1 || !args->Has("trial") || !args->Has("output")) {
    std::fprintf(stderr, "mcbench trace: %s\nusage: mcbench trace SPEC.json --trial K [--point P] "
                         "-o trace.csv [--map map.pgm] [--data ROOT] [--plugin-dir DIR]...\n",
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
  const bool want_map = args->Has("map");
  std::filesystem::path pgm, yaml;
  if (want_map) {
    pgm = args->Get("map");
    if (pgm.extension() != ".pgm") {
      PrintError("trace", "--map " + Printable(pgm.string()) + ": expected a file name ending in .pgm (the "
                          "YAML is written beside it, with the same stem)");
      return kExitBadInput;
    }
    yaml = pgm;
    yaml.replace_extension(".yaml");
  }
  TrialMap map;
  auto csv = TraceTrial(*plan, static_cast<std::size_t>(*point), static_cast<std::uint64_t>(*trial),
                        want_map ? &map : nullptr);
  if (!csv.ok()) {
    PrintError("trace", Describe(csv.error()));
    return kExitBadInput;
  }
  if (want_map && map.empty()) {
    PrintError("trace", "--map: point " + std::to_string(*point) + "'s filter builds no map (a "
                        "\"grid-mapping\" filter does)");
    return kExitBadInput;
  }
  if (!WriteFileAtomic(args->Get("output"), *csv, &error)) {
    PrintError("trace", error);
    return kExitFailure;
  }
  if (want_map && (!WriteFileAtomic(pgm.string(), EncodeMapPgm(map), &error) ||
                   !WriteFileAtomic(yaml.string(), EncodeMapYaml(map, pgm.filename().string()), &error))) {
    PrintError("trace", error);
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace mcb::cli
