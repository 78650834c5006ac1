#pragma once
// Checks that shard results are the shards of one job before they are merged: the same spec
// (compared by a hash of its normalised text, which the message shows), the same shard count,
// and every index 0..N-1 exactly once. The message names the files and what is wrong:
//   "shard 2 of 3 is missing; shard 1 is given twice (a.json, b.json)".
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mcb/runner/monte_carlo.h"

namespace mcb::slurm {

// 64-bit FNV-1a of the spec text, as 16 hex digits (a label for messages, not security).
std::string SpecHash(const std::string& spec_json);

// `names[i]` labels `shards[i]` (a file name). nullopt when they form one whole job.
std::optional<std::string> CheckShardSet(const std::vector<JobResult>& shards,
                                         const std::vector<std::string>& names);

}  // namespace mcb::slurm
