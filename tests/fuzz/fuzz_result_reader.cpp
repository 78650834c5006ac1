// The result reader of `mcbench merge` and `mcbench gate` (runner/result_json.h, gate/gate.h):
// any bytes -> a result or an InputError; a result merges with itself and gates against itself.
#include <utility>
#include <vector>

#include "fuzz_target.h"
#include "mcb/gate/gate.h"
#include "mcb/runner/result_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto result = mcb::ResultFromJson(mcb::fuzz::AsText(data, size), "result.json");
  if (!result.ok()) {
    if (result.error().message.empty()) mcb::fuzz::Finding();
    return 0;
  }
  (void)mcb::ResultToJson(*result);
  (void)mcb::SummaryTable(*result);
  (void)mcb::TrialsToCsv(*result);
  // The result as every shard of its job (indices 0..N-1), as `mcbench merge` gets them.
  const std::size_t n = result->shard_count <= 4 ? result->shard_count : 1;
  std::vector<mcb::JobResult> shards(n, *result);
  for (std::size_t i = 0; i < n; ++i) shards[i].shard_index = i;
  (void)mcb::MergeShards(std::move(shards));
  (void)mcb::gate::Compare(*result, *result, mcb::gate::CompareOptions{});
  return 0;
}
