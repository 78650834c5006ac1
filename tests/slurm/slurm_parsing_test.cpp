// The pieces of the Slurm support that need no cluster: Slurm's output formats, index lists,
// the scripts, the shard-set check before a merge, and the executor's shard count.
#include <gtest/gtest.h>

#include "serve/slurm_executor.h"
#include "slurm/shard_scripts.h"
#include "slurm/shard_set.h"
#include "slurm/slurm_client.h"

namespace mcb::slurm {
namespace {

TEST(SlurmIndexList, ParsesRangesListsAndThrottleAndFormatsThemBack) {
  EXPECT_EQ(ParseIndexList("0-3,5,7-8%2"), (std::vector<int>{0, 1, 2, 3, 5, 7, 8}));
  EXPECT_EQ(ParseIndexList("[1-2]"), (std::vector<int>{1, 2}));
  EXPECT_EQ(ParseIndexList("4"), (std::vector<int>{4}));
  EXPECT_FALSE(ParseIndexList("").has_value());
  EXPECT_FALSE(ParseIndexList("3-1").has_value());
  EXPECT_FALSE(ParseIndexList("a").has_value());
  EXPECT_EQ(FormatIndexList({5, 0, 1, 2, 7}), "0-2,5,7");
}

TEST(SlurmTaskStates, ReadsScontrolRecordsOfOneArrayOnly) {
  const std::string text =
      "JobId=4 ArrayJobId=4 ArrayTaskId=2-3 JobName=a JobState=PENDING Reason=Resources\n"
      "JobId=6 ArrayJobId=4 ArrayTaskId=1 JobName=a JobState=CANCELLED Reason=None\n"
      "JobId=5 ArrayJobId=4 ArrayTaskId=0 JobName=a JobState=RUNNING Reason=None\n"
      "JobId=9 ArrayJobId=8 ArrayTaskId=0 JobName=b JobState=FAILED Reason=NonZeroExitCode\n";
  const auto tasks = ParseScontrolTasks(text, "4");
  ASSERT_EQ(tasks.size(), 4u);
  EXPECT_EQ(tasks.at(0), TaskState::kRunning);
  EXPECT_EQ(tasks.at(1), TaskState::kCancelled);
  EXPECT_EQ(tasks.at(2), TaskState::kPending);
  EXPECT_EQ(tasks.at(3), TaskState::kPending);
}

TEST(SlurmTaskStates, ReadsSacctLinesWithPendingRangesAndCancelledBy) {
  const std::string text = "12_0|COMPLETED\n12_1|CANCELLED by 0\n12_[2-3]|PENDING\n120_0|FAILED\n12_4|OUT_OF_MEMORY\n";
  const auto tasks = ParseSacctTasks(text, "12");
  ASSERT_EQ(tasks.size(), 5u);
  EXPECT_EQ(tasks.at(0), TaskState::kCompleted);
  EXPECT_EQ(tasks.at(1), TaskState::kCancelled);
  EXPECT_EQ(tasks.at(3), TaskState::kPending);
  EXPECT_EQ(tasks.at(4), TaskState::kFailed);
  EXPECT_EQ(TaskStateFromSlurm("COMPLETING"), TaskState::kRunning);
  EXPECT_EQ(TaskStateFromSlurm("TIMEOUT"), TaskState::kFailed);
}

TEST(ShardScripts, ArrayScriptFixesTheShardCountAndMergeNamesEveryShard) {
  ShardLayout layout("/shared/work", 3);
  ShardScriptOptions o;
  o.mcbench = "/opt/mcbench";
  o.data_root = "/shared/data";
  o.partition = "long";
  o.sbatch_args = {"--mem=2G"};
  const std::string array = ShardArrayScript(layout, o);
  EXPECT_NE(array.find("#SBATCH --array=0-2\n"), std::string::npos) << array;
  EXPECT_NE(array.find("--shard \"$K/3\""), std::string::npos) << array;
  EXPECT_EQ(array.find("SLURM_ARRAY_TASK_COUNT\""), std::string::npos) << array;
  EXPECT_NE(array.find("#SBATCH --partition=long\n"), std::string::npos);
  EXPECT_NE(array.find("#SBATCH --mem=2G\n"), std::string::npos);
  EXPECT_NE(array.find("--data '/shared/data'"), std::string::npos);
  const std::string merge = MergeScript(layout, o, "/shared/out's.json");
  EXPECT_NE(merge.find("'/shared/work/shards/shard-2.json' -o '/shared/out'\\''s.json'"), std::string::npos)
      << merge;
}

JobResult Shard(std::uint64_t k, std::uint64_t n, const std::string& spec = "{\"a\":1}") {
  JobResult r;
  r.spec_json = spec;
  r.shard_index = k;
  r.shard_count = n;
  return r;
}

TEST(ShardSetCheck, NamesMissingAndDuplicatedShards) {
  auto problem = CheckShardSet({Shard(0, 4), Shard(2, 4), Shard(2, 4)}, {"a.json", "b.json", "c.json"});
  ASSERT_TRUE(problem.has_value());
  EXPECT_NE(problem->find("shards 1, 3 of 4 are missing"), std::string::npos) << *problem;
  EXPECT_NE(problem->find("shard 2 is given 2 times (b.json, c.json)"), std::string::npos) << *problem;
  EXPECT_FALSE(CheckShardSet({Shard(1, 2), Shard(0, 2)}, {"a", "b"}).has_value());
}

TEST(ShardSetCheck, RefusesShardsOfAnotherJobOrAnotherSplit) {
  auto spec = CheckShardSet({Shard(0, 2), Shard(1, 2, "{\"a\":2}")}, {"a.json", "b.json"});
  ASSERT_TRUE(spec.has_value());
  EXPECT_NE(spec->find("b.json is a shard of a different job (spec hash " + SpecHash("{\"a\":2}")), std::string::npos)
      << *spec;
  auto count = CheckShardSet({Shard(0, 2), Shard(1, 3)}, {"a.json", "b.json"});
  ASSERT_TRUE(count.has_value());
  EXPECT_NE(count->find("b.json is shard 1 of 3 but a.json is shard 0 of 2"), std::string::npos) << *count;
}

TEST(SlurmExecutorShards, FromTrialsPerShardWithinOneAndTheTrialCount) {
  serve::SlurmExecutorOptions o;
  o.trials_per_shard = 100;
  EXPECT_EQ(serve::SlurmExecutor::ShardCount(o, 250, 2), 5);  // 500 trials
  EXPECT_EQ(serve::SlurmExecutor::ShardCount(o, 3, 1), 1);
  o.shards = 8;
  EXPECT_EQ(serve::SlurmExecutor::ShardCount(o, 1000, 1), 8);
  EXPECT_EQ(serve::SlurmExecutor::ShardCount(o, 5, 1), 5);  // each shard needs a trial per point
}

}  // namespace
}  // namespace mcb::slurm
