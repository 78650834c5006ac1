// Retention: finished jobs past --max-jobs (and past --retain-days) are purged in the
// background with their space returned; DELETE /v1/jobs/{id}?purge=true purges one job.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "serve/job_store.h"
#include "serve/sqlite_db.h"
#include "server_test_support.h"

namespace mcb::serve {
namespace {

using nlohmann::json;
using testing::InProcessServer;
using testing::IsFinishedJson;
using testing::WaitForJob;

std::int64_t Pragma(const std::string& db_path, const std::string& name) {
  std::string error;
  auto db = Db::Open(db_path, &error);
  Statement st = db->Prepare("PRAGMA " + name);
  return st.Step() ? st.Int(0) : -1;
}

TEST(Retention, FinishedJobsBeyondMaxJobsArePurgedOldestFirstAndTheirPagesReturned) {
  ServeOptions o;
  o.max_jobs = 2;
  o.retention_interval_ms = 100;
  InProcessServer server(o);
  auto client = server.Client();
  std::vector<std::string> ids;
  for (int i = 0; i < 4; ++i) {
    ids.push_back(testing::Submit(client, *testing::RunnableSpec(30, 100 + i)));
    ASSERT_TRUE(IsFinishedJson(WaitForJob(client, ids.back(), IsFinishedJson)));
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline &&
         client.Get(("/v1/jobs/" + ids[1]).c_str())->status != 404)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(client.Get(("/v1/jobs/" + ids[0]).c_str())->status, 404);
  EXPECT_EQ(client.Get(("/v1/jobs/" + ids[1]).c_str())->status, 404);
  EXPECT_EQ(client.Get(("/v1/jobs/" + ids[2]).c_str())->status, 200);
  EXPECT_EQ(client.Get(("/v1/jobs/" + ids[3] + "/result").c_str())->status, 200);
  EXPECT_EQ(Pragma(server.db_path(), "auto_vacuum"), 2);  // incremental
  EXPECT_EQ(Pragma(server.db_path(), "freelist_count"), 0);
}

TEST(Retention, PurgeDeletesOneFinishedJobAndCancelsARunningOneFirst) {
  InProcessServer server;
  auto client = server.Client();
  const std::string done = testing::Submit(client, *testing::RunnableSpec(20, 5));
  ASSERT_TRUE(IsFinishedJson(WaitForJob(client, done, IsFinishedJson)));
  auto purged = client.Delete(("/v1/jobs/" + done + "?purge=true").c_str());
  ASSERT_TRUE(purged);
  EXPECT_EQ(purged->status, 200) << purged->body;
  EXPECT_EQ(json::parse(purged->body)["purged"], true);
  EXPECT_EQ(client.Get(("/v1/jobs/" + done).c_str())->status, 404);
  EXPECT_EQ(client.Delete(("/v1/jobs/" + done + "?purge=true").c_str())->status, 404);
  EXPECT_EQ(client.Delete(("/v1/jobs/" + done + "?purge=maybe").c_str())->status, 400);

  const std::string running = testing::Submit(client, *testing::RunnableSpec(100'000, 6));
  WaitForJob(client, running, [](const json& j) { return j["status"] != "queued"; });
  auto gone = client.Delete(("/v1/jobs/" + running + "?purge=true").c_str());
  ASSERT_TRUE(gone);
  EXPECT_EQ(gone->status, 200) << gone->body;
  EXPECT_EQ(client.Get(("/v1/jobs/" + running).c_str())->status, 404);
}

TEST(Retention, PurgeFinishedHonoursAgeAndCountAndNeverTouchesUnfinishedJobs) {
  testing::TempDir dir;
  std::string error;
  auto store = JobStore::Open((dir.path() / "r.db").string(), &error);
  ASSERT_NE(store, nullptr) << error;
  std::vector<std::string> ids;
  for (int i = 0; i < 5; ++i) {
    bool existed = false;
    ids.push_back(store->Insert(NewJob{"j", "{}", 1, 1000, {}}, &existed, &error)->id);
  }
  // finished at 1000, 2000, 3000; ids[3] running, ids[4] queued.
  for (int i = 0; i < 3; ++i)
    ASSERT_TRUE(store->Finish(ids[static_cast<std::size_t>(i)], JobStatus::kSucceeded, 1000 * (i + 1),
                              std::nullopt, "{}", ""));
  ASSERT_TRUE(store->MarkRunning(ids[3], 1500));
  EXPECT_EQ(store->PurgeFinished(1500, 0, &error), 1) << error;  // older than 1500 ms: ids[0]
  EXPECT_FALSE(store->Get(ids[0]).has_value());
  EXPECT_EQ(store->PurgeFinished(0, 1, &error), 1) << error;  // keep the newest finished one
  EXPECT_FALSE(store->Get(ids[1]).has_value());
  EXPECT_TRUE(store->Get(ids[2]).has_value());
  EXPECT_EQ(store->PurgeFinished(999'999, 0, &error), 1);
  EXPECT_TRUE(store->Get(ids[3]).has_value());
  EXPECT_TRUE(store->Get(ids[4]).has_value());
  EXPECT_FALSE(store->Purge(ids[3], &error));  // running: not purged
}

}  // namespace
}  // namespace mcb::serve
