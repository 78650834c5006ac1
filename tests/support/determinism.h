#pragma once
// The determinism contract (DESIGN.md) checked on one plan: two threads, and two shards merged,
// give the one-thread result byte for byte (timing aside).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "mcb/runner/monte_carlo.h"
#include "mcb/runner/result_json.h"
#include "support/result_compare.h"

namespace mcb::testing {

// The one-thread result of PLAN without its timing, after expecting that a two-thread run and
// the merge of a two-shard run (two threads each) equal it.
inline std::string ExpectIdenticalOnThreadsAndShards(const JobPlan& plan) {
  auto run = [&](int threads, std::uint64_t shard, std::uint64_t of) {
    RunOptions o;
    o.threads = threads;
    o.shard_index = shard;
    o.shard_count = of;
    return ResultToJson(RunJob(plan, o));
  };
  const std::string one = WithoutTiming(run(1, 0, 1));
  EXPECT_TRUE(one == WithoutTiming(run(2, 0, 1))) << "two threads differ from one";
  std::vector<JobResult> parts;
  for (std::uint64_t k = 0; k < 2; ++k) {
    auto part = ResultFromJson(run(2, k, 2), "part");
    if (!part.ok()) {
      ADD_FAILURE() << Describe(part.error());
      return one;
    }
    parts.push_back(*part);
  }
  auto merged = MergeShards(parts);
  if (!merged.ok()) {
    ADD_FAILURE() << Describe(merged.error());
    return one;
  }
  EXPECT_TRUE(WithoutTiming(ResultToJson(*merged)) == one) << "two shards merged differ from one run";
  return one;
}

}  // namespace mcb::testing
