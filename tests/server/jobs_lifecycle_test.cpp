// Jobs through their life over real HTTP: submit, poll, result (equal to RunJob of the same
// spec outside timing/engine), 409 before the end, cancel keeping the trials done, 429 on a
// full queue, and a burst of concurrent submissions. Needs a runnable robot (skips otherwise);
// nothing here depends on a robot's accuracy.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "mcb/runner/result_json.h"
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

// A job far too long to finish during a test (cancelled by the test).
TEST(ServeJobs, SubmitPollAndResultEqualRunJobOfTheSameSpec) {
  auto spec = RunnableSpec(6, 42);
  ASSERT_TRUE(spec) << "RunnableSpec: no bundled robot can run a job";
  InProcessServer server;
  auto client = server.Client();
  auto res = PostJob(client, *spec);
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 202) << res->body;
  const json accepted = json::parse(res->body);
  const std::string id = accepted["id"];
  EXPECT_EQ(res->get_header_value("Location"), "/v1/jobs/" + id);
  EXPECT_EQ(accepted["status"], "queued");
  EXPECT_EQ(accepted["links"]["result"], "/v1/jobs/" + id + "/result");

  const json job = WaitForJob(client, id, IsFinishedJson);
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_EQ(job["progress"]["trials_done"], 6);
  EXPECT_EQ(job["progress"]["trials_total"], 6);
  EXPECT_DOUBLE_EQ(job["progress"]["fraction"].get<double>(), 1.0);
  EXPECT_TRUE(job["started_at"].is_string());
  EXPECT_TRUE(job["finished_at"].is_string());
  EXPECT_TRUE(job["error"].is_null());

  auto result = client.Get(("/v1/jobs/" + id + "/result").c_str());
  ASSERT_EQ(result->status, 200);
  EXPECT_EQ(result->get_header_value("Content-Type"), "application/json");
  const std::string reference = testing::ReferenceResult(*spec);
  EXPECT_EQ(testing::WithoutTiming(result->body), testing::WithoutTiming(reference));

  auto csv = client.Get(("/v1/jobs/" + id + "/result?format=csv").c_str());
  ASSERT_EQ(csv->status, 200);
  EXPECT_EQ(csv->get_header_value("Content-Type"), "text/csv");
  EXPECT_EQ(csv->body.rfind("point,trial,", 0), 0u) << csv->body;
  EXPECT_EQ(testing::WithoutLastColumn(csv->body), testing::ReferenceCsvWithoutWallTime(*spec));
  auto bad_format = client.Get(("/v1/jobs/" + id + "/result?format=xml").c_str());
  EXPECT_EQ(bad_format->status, 400);
  // A finished job cannot be cancelled.
  EXPECT_EQ(client.Post(("/v1/jobs/" + id + "/cancel").c_str(), "", "application/json")->status, 409);
}

TEST(ServeJobs, ResultIs409UntilTheJobHasFinished) {
  auto spec = RunnableSpec(kLongTrials, 1);
  ASSERT_TRUE(spec) << "RunnableSpec: no bundled robot can run a job";
  InProcessServer server;
  auto client = server.Client();
  const std::string id = Submit(client, *spec);
  auto res = client.Get(("/v1/jobs/" + id + "/result").c_str());
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 409) << res->body;
  EXPECT_EQ(json::parse(res->body)["error"]["code"], "not_finished");
  client.Delete(("/v1/jobs/" + id).c_str());
}

TEST(ServeJobs, CancelStopsARunningJobAndKeepsTheTrialsDone) {
  auto spec = RunnableSpec(kLongTrials, 5);
  ASSERT_TRUE(spec) << "RunnableSpec: no bundled robot can run a job";
  InProcessServer server;
  auto client = server.Client();
  const std::string id = Submit(client, *spec);
  const json running = WaitForJob(client, id, [](const json& j) {
    return j["status"] == "running" && j["progress"]["trials_done"].get<int>() >= 2;
  });
  ASSERT_EQ(running["status"], "running") << running.dump();
  EXPECT_TRUE(running["progress"]["eta_s"].is_number());

  auto cancel = client.Post(("/v1/jobs/" + id + "/cancel").c_str(), "", "application/json");
  ASSERT_TRUE(cancel);
  ASSERT_EQ(cancel->status, 200) << cancel->body;  // stopped within the 3 s the handler waits
  const json job = json::parse(cancel->body);
  EXPECT_EQ(job["status"], "cancelled");
  const int done = job["progress"]["trials_done"];
  EXPECT_GE(done, 2);
  EXPECT_LT(done, kLongTrials);

  auto result = client.Get(("/v1/jobs/" + id + "/result").c_str());
  ASSERT_EQ(result->status, 200) << result->body;
  const json doc = json::parse(result->body);
  EXPECT_TRUE(doc["cancelled"].get<bool>());
  EXPECT_EQ(doc["points"][0]["per_trial"]["trial"].size(), static_cast<std::size_t>(done));
  // Cancelling again is harmless; DELETE is the same operation.
  EXPECT_EQ(client.Delete(("/v1/jobs/" + id).c_str())->status, 200);
}

TEST(ServeJobs, FullQueueGives429WithRetryAfterAndQueuedJobsCanBeCancelled) {
  auto spec = RunnableSpec(kLongTrials, 9);
  ASSERT_TRUE(spec) << "RunnableSpec: no bundled robot can run a job";
  ServeOptions options;
  options.max_queue = 2;
  InProcessServer server(options);
  auto client = server.Client();
  const std::string running = Submit(client, *spec);
  WaitForJob(client, running, [](const json& j) { return j["status"] == "running"; });
  const std::string q1 = Submit(client, *spec);
  const std::string q2 = Submit(client, *spec);
  auto full = PostJob(client, *spec);
  ASSERT_TRUE(full);
  EXPECT_EQ(full->status, 429) << full->body;
  EXPECT_EQ(json::parse(full->body)["error"]["code"], "queue_full");
  const int retry_after = std::stoi(full->get_header_value("Retry-After"));
  EXPECT_GE(retry_after, 1);
  EXPECT_LE(retry_after, 60);

  auto cancelled = client.Delete(("/v1/jobs/" + q1).c_str());
  EXPECT_EQ(json::parse(cancelled->body)["status"], "cancelled");
  auto no_result = client.Get(("/v1/jobs/" + q1 + "/result").c_str());
  EXPECT_EQ(no_result->status, 409);
  EXPECT_EQ(PostJob(client, *spec)->status, 202);  // room again
  auto metrics = client.Get("/metrics");
  EXPECT_NE(metrics->body.find("mcbench_queue_length 2"), std::string::npos) << metrics->body;
  EXPECT_NE(metrics->body.find("mcbench_jobs{status=\"cancelled\"} 1"), std::string::npos);
  for (const auto& id : {running, q2}) client.Delete(("/v1/jobs/" + id).c_str());
}

TEST(ServeJobs, BurstOfConcurrentSubmissionsGets202Or429AndEveryAcceptedJobSucceeds) {
  auto spec = RunnableSpec(2, 11);
  ASSERT_TRUE(spec) << "RunnableSpec: no bundled robot can run a job";
  ServeOptions options;
  options.max_queue = 8;
  options.workers = 2;
  InProcessServer server(options);
  std::mutex mutex;
  std::vector<std::string> accepted;
  std::vector<int> statuses;
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&] {
      auto client = server.Client();
      for (int i = 0; i < 5; ++i) {
        auto res = PostJob(client, *spec);
        std::lock_guard lock(mutex);
        statuses.push_back(res ? res->status : -1);
        if (res && res->status == 202) accepted.push_back(json::parse(res->body)["id"]);
      }
    });
  }
  for (auto& th : threads) th.join();
  ASSERT_EQ(statuses.size(), 40u);
  for (int s : statuses) EXPECT_TRUE(s == 202 || s == 429) << s;
  ASSERT_FALSE(accepted.empty());
  auto client = server.Client();
  for (const auto& id : accepted) {
    const json job = WaitForJob(client, id, IsFinishedJson);
    EXPECT_EQ(job["status"], "succeeded") << job.dump();
  }
  auto listed = client.Get("/v1/jobs?status=succeeded&page_size=100");
  EXPECT_EQ(json::parse(listed->body)["jobs"].size(), accepted.size());
}

}  // namespace
}  // namespace mcb::serve
