// `mcbench filters [--json | --markdown] [--plugin-dir DIR]...`: every estimator the engine can
// run (built-in and from plugins) with its parameter table and where it comes from.
#include <cstdio>

#include "cli_args.h"
#include "cli_common.h"
#include "commands.h"
#include "mcb/runner/filter_listing.h"

namespace mcb::cli {

int FiltersCommand(int argc, char** argv, int first) {
  std::string error;
  auto args = Args::Parse(argc, argv, first,
                          {{"json", 0, false}, {"markdown", 0, false}, {kPluginDirOption}}, &error);
  if (!args || !args->positionals().empty() || (args->Has("json") && args->Has("markdown"))) {
    std::fprintf(stderr, "mcbench filters: %s\nusage: mcbench filters [--json | --markdown] "
                         "[--plugin-dir DIR]...\n",
                 !args ? Printable(error).c_str() : "expected no positional arguments and one format");
    return kExitBadInput;
  }
  auto filters = LoadFilters(args->GetAll(kPluginDirOption), &error);
  if (!filters) {
    PrintError("filters", error);
    return kExitBadInput;
  }
  const std::string out = args->Has("json")       ? FiltersJson(*filters)
                          : args->Has("markdown") ? FiltersMarkdown(*filters)
                                                  : FiltersText(*filters);
  std::fputs(out.c_str(), stdout);
  return kExitOk;
}

}  // namespace mcb::cli
