// The determinism contract (DESIGN.md): same spec -> byte-identical results (timing and engine
// metadata aside) on any thread count, on repeated runs, and when split into shards and merged;
// trial k of every sweep point sees the same simulated world (common random numbers).
#include "mcb/runner/monte_carlo.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <filesystem>
#include <sstream>
#include <unistd.h>

#include "mcb/runner/result_json.h"
#include "mcb/runner/trace.h"
#include "support/plan_fixture.h"
#include "support/result_compare.h"

namespace mcb {
namespace {

class MonteCarloRunner : public testing::PlanFixture {
 protected:
  JobPlan Plan(const std::string& spec) {
    auto plan = TryPlan(spec);
    EXPECT_TRUE(plan.ok()) << Describe(plan.error());
    return plan.ok() ? std::move(*plan) : JobPlan{};
  }
  std::string Run(const JobPlan& plan, int threads, std::uint64_t shard = 0, std::uint64_t of = 1) {
    RunOptions o;
    o.threads = threads;
    o.shard_index = shard;
    o.shard_count = of;
    return ResultToJson(RunJob(plan, o));
  }
};

const char* kRailSweep = R"({"version": 1, "name": "det", "scenario": "rail-sim", "trials": 12,
  "seed": 99, "filter": {"type": "ekf", "sensors": ["sonar1", "ir3", "ir4"]},
  "sweep": {"method": "grid", "parameters": {"filter.fusion": {"values": ["sequential", "blue"]}}}})";

TEST_F(MonteCarloRunner, SameSeedGivesIdenticalResultsOnOneAndTwoThreads) {
  const JobPlan plan = Plan(kRailSweep);
  ASSERT_EQ(plan.points.size(), 2u);
  const std::string one = testing::WithoutTiming(Run(plan, 1));
  EXPECT_TRUE(one == testing::WithoutTiming(Run(plan, 2)));
  EXPECT_TRUE(one == testing::WithoutTiming(Run(plan, 2)));  // and across repeated runs
}

TEST_F(MonteCarloRunner, ShardsMergeToTheUnsplitResult) {
  const JobPlan plan = Plan(kRailSweep);
  std::vector<JobResult> parts;
  for (std::uint64_t k = 0; k < 3; ++k) {
    auto part = ResultFromJson(Run(plan, 2, k, 3), "part");
    ASSERT_TRUE(part.ok()) << Describe(part.error());
    parts.push_back(*part);
  }
  auto merged = MergeShards(parts);
  ASSERT_TRUE(merged.ok()) << Describe(merged.error());
  EXPECT_TRUE(testing::WithoutTiming(ResultToJson(*merged)) == testing::WithoutTiming(Run(plan, 2)));
  parts.pop_back();
  EXPECT_FALSE(MergeShards(parts).ok());  // a missing shard is an error, not a short result
}

TEST_F(MonteCarloRunner, DifferentSeedsGiveDifferentWorlds) {
  const JobPlan a = Plan(kRailSweep);
  std::string other = kRailSweep;
  other.replace(other.find("\"seed\": 99"), 10, "\"seed\": 98");
  const JobPlan b = Plan(other);
  EXPECT_TRUE(testing::WithoutTiming(Run(a, 2)) != testing::WithoutTiming(Run(b, 2)));
}

// Column `name` of a trace CSV.
std::vector<std::string> TraceColumn(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
  const auto col = std::find(header.begin(), header.end(), name) - header.begin();
  std::vector<std::string> out;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string cell;
    for (long i = 0; i <= col; ++i) std::getline(ls, cell, ',');
    out.push_back(cell);
  }
  return out;
}

TEST_F(MonteCarloRunner, TrialKSeesTheSameWorldAtEverySweepPoint) {
  const JobPlan plan = Plan(kRailSweep);
  auto p0 = TraceTrial(plan, 0, 5), p1 = TraceTrial(plan, 1, 5), other = TraceTrial(plan, 1, 6);
  ASSERT_TRUE(p0.ok() && p1.ok() && other.ok());
  EXPECT_EQ(TraceColumn(*p0, "truth_x_m"), TraceColumn(*p1, "truth_x_m"));
  EXPECT_NE(TraceColumn(*p0, "truth_x_m"), TraceColumn(*other, "truth_x_m"));
}

TEST_F(MonteCarloRunner, TraceReproducesTheTrialOfTheJob) {
  const JobPlan plan = Plan(kRailSweep);
  const JobResult result = RunJob(plan, RunOptions{});
  auto trace = TraceTrial(plan, 1, 3);
  ASSERT_TRUE(trace.ok());
  double sq = 0;
  std::size_t n = 0;
  for (const auto& cell : TraceColumn(*trace, "position_error_m")) {
    if (cell.empty()) continue;
    const double e = std::stod(cell);
    sq += e * e;
    ++n;
  }
  ASSERT_GT(n, 100u);
  const double from_job = result.points[1].outcomes[3].Get(Metric::kPositionRmse);
  EXPECT_NEAR(std::sqrt(sq / n), from_job, 1e-9 * from_job + 1e-12);  // trace prints 10 digits
  EXPECT_FALSE(TraceTrial(plan, 2, 0).ok());
  EXPECT_FALSE(TraceTrial(plan, 0, 12).ok());
}

TEST_F(MonteCarloRunner, ParticleFilterIsDeterministicAcrossThreads) {
  const JobPlan plan = Plan(R"({"version": 1, "scenario": "lab-sim", "trials": 4, "seed": 5,
      "filter": {"type": "particle", "particles": 200, "init": {"type": "pose"}}})");
  EXPECT_TRUE(testing::WithoutTiming(Run(plan, 1)) == testing::WithoutTiming(Run(plan, 2)));
}

// The lab grid's alignment from the on-disk cache (robots/planar/grid_alignment_cache.h) gives
// the same result, byte for byte, as computing it: on a miss that stores it, on a hit, and
// without a cache.
TEST_F(MonteCarloRunner, LabJobIsTheSameWithAndWithoutACachedGridAlignment) {
  const std::string spec = R"({"version": 1, "scenario": "lab-global", "trials": 1, "seed": 3,
      "filter": {"type": "particle", "particles": 300}})";
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("mcb_monte_carlo_cache_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  auto run_with = [&](const DiskCache& disk) {
    DataCache cache(disk);
    auto plan = PlanJob(spec, *data_, *catalog_, JobLimits{}, cache);
    EXPECT_TRUE(plan.ok()) << Describe(plan.error());
    return plan.ok() ? testing::WithoutTiming(Run(*plan, 1)) : std::string();
  };
  const std::string uncached = run_with(DiskCache());
  const std::string miss = run_with(DiskCache(dir));
  int entries = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    entries += e.path().extension() == ".entry";
  EXPECT_EQ(entries, 1);  // the alignment was stored
  const std::string hit = run_with(DiskCache(dir));
  std::filesystem::remove_all(dir);
  ASSERT_FALSE(uncached.empty());
  EXPECT_TRUE(miss == uncached);
  EXPECT_TRUE(hit == uncached);
}

TEST_F(MonteCarloRunner, PairedDifferenceToTheReferenceIsReported) {
  const JobPlan plan = Plan(kRailSweep);
  const auto doc = nlohmann::json::parse(Run(plan, 2));
  EXPECT_FALSE(doc["points"][0].contains("paired"));
  const auto& paired = doc["points"][1]["paired"]["position_rmse"];
  EXPECT_EQ(paired["n"], 12);
  const double mean = paired["mean"];
  EXPECT_LE(paired["ci95"][0].get<double>(), mean);
  EXPECT_GE(paired["ci95"][1].get<double>(), mean);
}

TEST_F(MonteCarloRunner, CancelKeepsTheTrialsAlreadyDone) {
  const JobPlan plan = Plan(kRailSweep);
  std::atomic<bool> cancel{true};
  RunOptions o;
  o.cancel = &cancel;
  const JobResult r = RunJob(plan, o);
  EXPECT_TRUE(r.cancelled);
  std::size_t ran = 0;
  for (const auto& p : r.points) ran += p.outcomes.size();
  EXPECT_EQ(ran, 0u);
}

}  // namespace
}  // namespace mcb
