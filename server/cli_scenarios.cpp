// `mcbench scenarios [--json]`: the bundled scenarios.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli_args.h"
#include "cli_common.h"
#include "commands.h"

namespace mcb::cli {

int ScenariosCommand(int argc, char** argv, int first) {
  std::string error;
  auto args = Args::Parse(argc, argv, first, {{"json", 0, false}}, &error);
  if (!args || !args->positionals().empty()) {
    std::fprintf(stderr, "mcbench scenarios: %s\nusage: mcbench scenarios [--json]\n",
                 args ? "takes no arguments" : Printable(error).c_str());
    return kExitBadInput;
  }
  auto catalog = LoadCatalog(&error);
  if (!catalog) {
    PrintError("scenarios", error);
    return kExitBadInput;
  }
  if (args->Has("json")) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const auto& e : catalog->entries())
      list.push_back({{"name", e.name}, {"robot", e.robot}, {"description", e.description},
                      {"scenario", nlohmann::ordered_json::parse(e.scenario_json)}});
    std::printf("%s\n", list.dump(2).c_str());
    return kExitOk;
  }
  std::printf("%-18s %-7s %s\n", "NAME", "ROBOT", "DESCRIPTION");
  for (const auto& e : catalog->entries())
    std::printf("%-18s %-7s %s\n", e.name.c_str(), e.robot.c_str(), e.description.c_str());
  return kExitOk;
}

}  // namespace mcb::cli
