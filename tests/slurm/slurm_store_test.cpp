// Schema version 4 (store_schema.h): jobs of older databases are "local" jobs, and the slurm
// executor's arrays round-trip through the store in submission order.
#include <gtest/gtest.h>

#include <filesystem>

#include "serve/job_store.h"
#include "serve/slurm_store.h"
#include "serve/store_schema.h"

namespace mcb::serve {
namespace {

TEST(SlurmStoreMigration, VersionThreeJobsBecomeLocalJobsAndArraysRoundTrip) {
  char pattern[] = "/tmp/mcbstore.XXXXXX";
  ASSERT_NE(::mkdtemp(pattern), nullptr);
  const std::filesystem::path dir = pattern;
  const std::string path = (dir / "jobs.db").string();
  std::string error;
  {
    auto db = Db::Open(path, &error);
    ASSERT_TRUE(db.has_value()) << error;
    ASSERT_TRUE(MigrateSchema(*db, 3, &error)) << error;
    ASSERT_TRUE(db->Exec("INSERT INTO jobs (id, seq, name, status, spec, trials_total, trials_done, created_ms) "
                         "VALUES ('jold', 1, 'old', 'running', '{}', 4, 1, 5);", &error)) << error;
  }
  auto jobs = JobStore::Open(path, &error);
  ASSERT_NE(jobs, nullptr) << error;
  EXPECT_EQ(jobs->Get("jold")->executor, "local");
  auto store = SlurmStore::Open(path, &error);
  ASSERT_NE(store, nullptr) << error;
  EXPECT_TRUE(store->Arrays("jold").empty());
  ASSERT_TRUE(store->AddArray("jold", {{"17", {0, 1, 2}}, 3, "/w/jold"}, 100, &error)) << error;
  ASSERT_TRUE(store->AddArray("jold", {{"23", {1}}, 3, "/w/jold"}, 200, &error)) << error;
  ASSERT_TRUE(store->SetExecutor("jold", "slurm"));
  ASSERT_TRUE(store->SetTrialsDone("jold", 3));
  const auto arrays = store->Arrays("jold");
  ASSERT_EQ(arrays.size(), 2u);
  EXPECT_EQ(arrays[0].submission.array_id, "17");
  EXPECT_EQ(arrays[0].submission.indices, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(arrays[1].submission.array_id, "23");
  EXPECT_EQ(arrays[1].submission.indices, (std::vector<int>{1}));
  EXPECT_EQ(arrays[1].shard_count, 3);
  EXPECT_EQ(arrays[1].work_dir, "/w/jold");
  const auto job = jobs->Get("jold");
  EXPECT_EQ(job->executor, "slurm");
  EXPECT_EQ(job->trials_done, 3);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mcb::serve
