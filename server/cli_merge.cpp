// `mcbench merge part-*.json -o result.json`: joins the shards of one job, after checking
// that they are exactly that (slurm/shard_set.h names what is missing or given twice).
#include <cstdio>

#include "cli_args.h"
#include "cli_common.h"
#include "commands.h"
#include "mcb/runner/result_json.h"
#include "slurm/shard_set.h"

namespace mcb::cli {

int MergeCommand(int argc, char** argv, int first) {
  std::string error;
  auto args = Args::Parse(argc, argv, first, {{"output", 'o'}}, &error);
  if (!args || args->positionals().empty() || !args->Has("output")) {
    std::fprintf(stderr, "mcbench merge: %s\nusage: mcbench merge PART.json... -o result.json\n",
                 !args ? Printable(error).c_str() : "expected shard results and -o");
    return kExitBadInput;
  }
  std::vector<JobResult> shards;
  for (const auto& path : args->positionals()) {
    auto text = ReadFile(path, &error);
    if (!text) {
      PrintError("merge", error);
      return kExitBadInput;
    }
    auto r = ResultFromJson(*text, path);
    if (!r.ok()) {
      PrintError("merge", Describe(r.error()));
      return kExitBadInput;
    }
    shards.push_back(std::move(*r));
  }
  // The parts must be the shards of one job: same spec, same count, every index once.
  if (auto problem = slurm::CheckShardSet(shards, args->positionals())) {
    PrintError("merge", *problem);
    return kExitBadInput;
  }
  auto merged = MergeShards(std::move(shards));
  if (!merged.ok()) {
    PrintError("merge", Describe(merged.error()));
    return kExitBadInput;
  }
  if (!WriteFileAtomic(args->Get("output"), ResultToJson(*merged), &error)) {
    PrintError("merge", error);
    return kExitFailure;
  }
  std::fputs(SummaryTable(*merged).c_str(), stdout);
  return kExitOk;
}

}  // namespace mcb::cli
