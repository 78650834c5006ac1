// Each job runs in its own worker process: a worker killed by a signal, one running past
// --job-timeout and one running out of --job-memory-limit each fail their job with the cause
// named, while the service keeps answering and runs the next job; a cancel stops the worker
// quickly. Needs a runnable robot (skips otherwise); no timing is asserted beyond generous
// bounds for the cancel.
#include <signal.h>

#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "server_test_support.h"

namespace mcb::serve {
namespace {

using nlohmann::json;
using testing::InProcessServer;
using testing::IsFinishedJson;
using testing::PostJob;
using testing::RunnableSpec;
using testing::Submit;
using testing::WaitForJob;
using testing::kLongTrials;

// Far too long to finish during a test.
// Waits until the job's worker is running and has finished a trial; returns the job.
json WaitUntilWorking(httplib::Client& client, const std::string& id) {
  return WaitForJob(client, id, [](const json& j) {
    return IsFinishedJson(j) ||
           (j["worker_pid"].is_number() && j["progress"]["trials_done"].get<std::int64_t>() > 0);
  });
}

void ExpectTheServiceStillRunsJobs(httplib::Client& client) {
  auto health = client.Get("/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  const std::string id = Submit(client, *RunnableSpec(4, 9));
  const json next = WaitForJob(client, id, IsFinishedJson);
  EXPECT_EQ(next["status"], "succeeded") << next.dump();
  EXPECT_EQ(next["progress"]["trials_done"], 4);
}

class WorkerKilled : public ::testing::TestWithParam<int> {};

TEST_P(WorkerKilled, FailsTheJobNamingTheSignalAndTheServiceRunsTheNextJob) {
  auto spec = RunnableSpec(kLongTrials, 5);
  ASSERT_TRUE(spec) << "RunnableSpec: no bundled robot can run a job";
  InProcessServer server;
  auto client = server.Client();
  const std::string id = Submit(client, *spec);
  const json running = WaitUntilWorking(client, id);
  ASSERT_EQ(running["status"], "running") << running.dump();
  const pid_t pid = running["worker_pid"].get<pid_t>();
  ASSERT_EQ(kill(pid, GetParam()), 0);

  const json job = WaitForJob(client, id, IsFinishedJson);
  ASSERT_EQ(job["status"], "failed") << job.dump();
  const std::string error = job["error"];
  const std::string named = "signal " + std::to_string(GetParam()) + " (" + SignalName(GetParam()) + ")";
  EXPECT_NE(error.find("worker process killed by " + named), std::string::npos) << error;
  EXPECT_NE(error.find(" of " + std::to_string(kLongTrials) + " trials"), std::string::npos) << error;
  EXPECT_TRUE(job["worker_pid"].is_null());
  ExpectTheServiceStillRunsJobs(client);
}

INSTANTIATE_TEST_SUITE_P(Signals, WorkerKilled, ::testing::Values(SIGSEGV, SIGKILL),
                         [](const ::testing::TestParamInfo<int>& p) { return SignalName(p.param); });

TEST(WorkerLimits, JobTimeoutKillsALongJobAndNamesTheTimeout) {
  auto spec = RunnableSpec(kLongTrials, 6);
  ASSERT_TRUE(spec) << "RunnableSpec: no bundled robot can run a job";
  ServeOptions options;
  options.job_timeout_s = 1;
  InProcessServer server(options);
  auto client = server.Client();
  const std::string id = Submit(client, *spec);
  const json job = WaitForJob(client, id, IsFinishedJson);
  ASSERT_EQ(job["status"], "failed") << job.dump();
  const std::string error = job["error"];
  EXPECT_NE(error.find("job timeout (--job-timeout 1 s)"), std::string::npos) << error;
  auto health = client.Get("/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
}

TEST(WorkerLimits, MemoryLimitFailsAJobThatNeedsMoreAndTheServiceRunsTheNextJob) {
  ASSERT_TRUE(RunnableSpec(1, 1)) << "RunnableSpec: no bundled robot can run a job";
  // A million particles need well over 64 MiB of address space.
  const json big = {
      {"version", 1}, {"name", "too-big"}, {"trials", 2}, {"seed", 3},
      {"scenario", {{"robot", "planar"},
                    {"source", {{"type", "simulated"}, {"beacons", "enmt482/planar/beacon_map.csv"},
                                {"path", "enmt482/planar/data.csv"}}}}},
      {"filter", {{"type", "particle"}, {"particles", 1'000'000}, {"init", {{"type", "pose"}}}}}};
  ServeOptions options;
  options.job_memory_limit_bytes = 64u << 20;
  options.limits.max_particle_steps = 1e18;
  InProcessServer server(options);
  auto client = server.Client();
  auto res = PostJob(client, big.dump());
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 202) << "the planar particle job is not accepted: " << res->body;
  const std::string id = json::parse(res->body)["id"];
  const json job = WaitForJob(client, id, IsFinishedJson);
  ASSERT_EQ(job["status"], "failed") << job.dump();
  const std::string error = job["error"];
  EXPECT_NE(error.find("memory"), std::string::npos) << error;
  ExpectTheServiceStillRunsJobs(client);
}

TEST(WorkerCancel, CancelStopsTheWorkerQuicklyAndTheJobIsCancelled) {
  auto spec = RunnableSpec(kLongTrials, 8);
  ASSERT_TRUE(spec) << "RunnableSpec: no bundled robot can run a job";
  InProcessServer server;
  auto client = server.Client();
  const std::string id = Submit(client, *spec);
  const json running = WaitUntilWorking(client, id);
  ASSERT_EQ(running["status"], "running") << running.dump();
  const pid_t pid = running["worker_pid"].get<pid_t>();

  const auto start = std::chrono::steady_clock::now();
  auto res = client.Post(("/v1/jobs/" + id + "/cancel").c_str());
  ASSERT_TRUE(res);
  EXPECT_LT(res->status, 300) << res->body;
  const json job = WaitForJob(client, id, IsFinishedJson, std::chrono::seconds(30));
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(job["status"], "cancelled") << job.dump();
  EXPECT_LT(took, 2.5) << "the cancel is a contract: the worker stops within about a second";
  EXPECT_GT(job["progress"]["trials_done"].get<std::int64_t>(), 0);
  EXPECT_NE(kill(pid, 0), 0) << "the worker process is still there";
  ExpectTheServiceStillRunsJobs(client);
}

}  // namespace
}  // namespace mcb::serve
