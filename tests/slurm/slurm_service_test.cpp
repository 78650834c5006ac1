// `mcbench serve --executor slurm` on a real one-node Slurm cluster: a submitted sweep runs as
// one job array and ends with the result the local executor gives; a service killed with
// SIGKILL while the array runs is restarted and follows the same array (its id is in the
// store) to the same result, without submitting the job again.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <thread>

#include "server_test_support.h"
#include "serve/slurm_store.h"
#include "slurm/slurm_cluster.h"

namespace mcb::serve::testing {
namespace {

constexpr const char* kSweep =
    R"({"version": 1, "name": "slurm-sweep", "scenario": "rail-sim",
        "filter": {"type": "ekf", "sensors": ["sonar1", "ir3", "ir4"]}, "trials": 90, "seed": 5,
        "sweep": {"method": "grid", "parameters": {"filter.fusion": {"values": ["sequential", "blue"]}}}})";

// The same job with enough trials that its tasks are still running when it is cancelled.
std::string LongSweep() {
  std::string s = kSweep;
  s.replace(s.find("\"trials\": 90"), 12, "\"trials\": 3000");
  return s;
}

std::vector<std::string> ServeArgs() {
  return {"--executor", "slurm", "--slurm-shards", "3", "--slurm-poll-ms", "300"};
}

std::string Result(httplib::Client& c, const std::string& id) {
  auto r = c.Get("/v1/jobs/" + id + "/result");
  return r && r->status == 200 ? r->body : "";
}

TEST(SlurmExecutorService, SweepRunsAsOneArrayToTheLocalResultAndSurvivesAKilledService) {
  mcb::testing::SlurmCluster cluster;
  ASSERT_TRUE(cluster.started()) << cluster.start_log();
  TempDir dir;
  const std::string db = (dir.path() / "jobs.db").string();
  const std::string log = (dir.path() / "serve.log").string();
  const std::string reference = WithoutTiming(ReferenceResult(kSweep));

  auto server = std::make_unique<ServerProcess>(db, log, ServeArgs());
  ASSERT_GT(server->port(), 0) << mcb::testing::Slurp(log);
  auto client = server->Client();

  // 1. Uninterrupted: the job array's merged shards are the local executor's result.
  const std::string first = Submit(client, kSweep);
  ASSERT_FALSE(first.empty());
  nlohmann::json shards_seen;
  const nlohmann::json done = WaitForJob(client, first, [&](const nlohmann::json& j) {
    if (j.contains("slurm") && j["slurm"].is_object()) shards_seen = j["slurm"];
    return IsFinishedJson(j);
  }, std::chrono::seconds(120));
  ASSERT_EQ(done["status"], "succeeded") << done.dump() << mcb::testing::Slurp(log);
  EXPECT_EQ(done["executor"], "slurm");
  EXPECT_EQ(done["progress"]["trials_done"], 180);
  ASSERT_TRUE(shards_seen.is_object()) << "no per-shard status while it ran";
  EXPECT_EQ(shards_seen["shard_count"], 3);
  EXPECT_EQ(shards_seen["shards"].size(), 3u);
  EXPECT_EQ(WithoutTiming(Result(client, first)), reference);

  // 2. Killed while its array runs, then restarted on the same database.
  const std::string second = Submit(client, kSweep);
  ASSERT_FALSE(second.empty());
  // Under a loaded machine planning and sbatch can be slow: the same 120 s as the other waits.
  const nlohmann::json running = WaitForJob(client, second, [](const nlohmann::json& j) {
    return IsFinishedJson(j) || (j.contains("slurm") && !j["slurm"]["arrays"].empty());
  }, std::chrono::seconds(120));
  ASSERT_EQ(running["status"], "running") << running.dump() << mcb::testing::Slurp(log);
  const std::string array_id = running["slurm"]["arrays"][0];
  server->Kill(SIGKILL);
  server->Wait(std::chrono::seconds(10));
  server.reset();
  // The array goes on without the service.
  const auto [rc, tasks] = mcb::testing::Shell("squeue -h -j " + array_id + " -o %i");
  EXPECT_EQ(rc, 0);

  server = std::make_unique<ServerProcess>(db, log, ServeArgs());
  ASSERT_GT(server->port(), 0) << mcb::testing::Slurp(log);
  auto client2 = server->Client();
  const nlohmann::json resumed = WaitForJob(client2, second, IsFinishedJson, std::chrono::seconds(120));
  ASSERT_EQ(resumed["status"], "succeeded") << resumed.dump() << mcb::testing::Slurp(log);
  EXPECT_EQ(resumed["executor"], "slurm");
  EXPECT_EQ(WithoutTiming(Result(client2, second)), reference);
  // Followed, not submitted again: one array for the job in the store.
  std::string error;
  auto store = SlurmStore::Open(db, &error);
  ASSERT_TRUE(store) << error;
  const auto arrays = store->Arrays(second);
  ASSERT_EQ(arrays.size(), 1u);
  EXPECT_EQ(arrays[0].submission.array_id, array_id);
  EXPECT_NE(mcb::testing::Slurp(log).find("\"slurm_resume\""), std::string::npos);
}

TEST(SlurmExecutorService, CancelRunsScancelOnTheJobsArray) {
  mcb::testing::SlurmCluster cluster;
  ASSERT_TRUE(cluster.started()) << cluster.start_log();
  TempDir dir;
  const std::string db = (dir.path() / "jobs.db").string();
  const std::string log = (dir.path() / "serve.log").string();
  ServerProcess server(db, log, ServeArgs());
  ASSERT_GT(server.port(), 0) << mcb::testing::Slurp(log);
  auto client = server.Client();
  const std::string id = Submit(client, LongSweep());
  ASSERT_FALSE(id.empty());
  const nlohmann::json running = WaitForJob(client, id, [](const nlohmann::json& j) {
    return IsFinishedJson(j) || (j.contains("slurm") && !j["slurm"]["arrays"].empty());
  });
  ASSERT_EQ(running["status"], "running") << running.dump();
  const std::string array_id = running["slurm"]["arrays"][0];
  auto r = client.Post("/v1/jobs/" + id + "/cancel");
  ASSERT_TRUE(r);
  const nlohmann::json cancelled = WaitForJob(client, id, IsFinishedJson);
  EXPECT_EQ(cancelled["status"], "cancelled") << cancelled.dump();
  // scancel: no task of the array is left pending or running.
  std::string left = "?";
  for (int i = 0; i < 100 && !left.empty(); ++i) {
    left = mcb::testing::Shell("squeue -h -j " + array_id + " -t PD,R,CG -o %i").second;
    if (!left.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_EQ(left, "");
  const std::string state = mcb::testing::Shell("scontrol show job " + array_id + " -o").second;
  EXPECT_NE(state.find("JobState=CANCELLED"), std::string::npos) << state;
}

}  // namespace
}  // namespace mcb::serve::testing
