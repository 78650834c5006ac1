// Issue 13 item 4: a damaged or foreign database is refused at open, never served as empty;
// item 5: one service per database (the lock). Real database files, damaged by hand.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "serve/job_store.h"
#include "serve/store_lock.h"
#include "serve/store_schema.h"
#include "server_test_support.h"

namespace mcb::serve {
namespace {

using testing::TempDir;

// A store at the current version holding `jobs` finished jobs, closed (WAL checkpointed).
std::string MakeStore(const TempDir& dir, int jobs) {
  const std::string path = (dir.path() / "jobs.db").string();
  std::string error;
  auto store = JobStore::Open(path, &error);
  EXPECT_NE(store, nullptr) << error;
  for (int i = 0; i < jobs; ++i) {
    bool existed = false;
    auto job = store->Insert(NewJob{"j" + std::to_string(i), std::string(300, 'x'), 4, 1000, {}},
                             &existed, &error);
    EXPECT_TRUE(job.has_value()) << error;
    EXPECT_TRUE(store->Finish(job->id, JobStatus::kSucceeded, 2000, std::nullopt,
                              std::string(2000, 'r'), "csv"));
  }
  return path;
}

// Overwrites `bytes` bytes of the file at `offset` with a pattern that is no b-tree page.
void Scribble(const std::string& path, std::streamoff offset, std::size_t bytes) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  ASSERT_TRUE(f.good()) << path;
  f.seekp(offset);
  for (std::size_t i = 0; i < bytes; ++i) f.put(static_cast<char>(0xA5 ^ (i * 37)));
}

int PageSize(const std::string& path) {
  std::string error;
  auto db = Db::Open(path, &error);
  Statement st = db->Prepare("PRAGMA page_size");
  return st.Step() ? static_cast<int>(st.Int(0)) : 4096;
}

TEST(StoreOpen, AHealthyStoreOpensWithItsJobs) {
  TempDir dir;
  const std::string path = MakeStore(dir, 3);
  std::string error;
  auto store = JobStore::Open(path, &error, /*check_integrity=*/true);
  ASSERT_NE(store, nullptr) << error;
  EXPECT_EQ(store->List(std::nullopt, 0, 10).size(), 3u);
}

TEST(StoreOpen, GarbageInPageTwoIsRefusedNotServedAsEmpty) {
  TempDir dir;
  const std::string path = MakeStore(dir, 20);
  const int page = PageSize(path);
  Scribble(path, page + 16, 200);  // page 2, past its first bytes
  std::string error;
  EXPECT_EQ(JobStore::Open(path, &error, /*check_integrity=*/true), nullptr);
  EXPECT_NE(error.find("damaged"), std::string::npos) << error;
  EXPECT_NE(error.find(path), std::string::npos) << error;
}

TEST(StoreOpen, ADroppedJobsTableIsRefused) {
  TempDir dir;
  const std::string path = MakeStore(dir, 2);
  {
    std::string error;
    auto db = Db::Open(path, &error);
    ASSERT_TRUE(db->Exec("DROP TABLE jobs;", &error)) << error;
  }
  std::string error;
  EXPECT_EQ(JobStore::Open(path, &error, true), nullptr);
  EXPECT_NE(error.find("not an mcbench job store at schema version " + std::to_string(kSchemaVersion)),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("missing index jobs_idempotency_key, index jobs_status_seq, table jobs"),
            std::string::npos)
      << error;
}

TEST(StoreOpen, AForeignDatabaseWithAUserVersionIsRefused) {
  TempDir dir;
  const std::string path = (dir.path() / "foreign.db").string();
  {
    std::string error;
    auto db = Db::Open(path, &error);
    ASSERT_TRUE(db->Exec("CREATE TABLE photos (id INTEGER PRIMARY KEY, blob BLOB);"
                         "PRAGMA user_version = 2;",
                         &error))
        << error;
  }
  std::string error;
  EXPECT_EQ(JobStore::Open(path, &error, true), nullptr);
  EXPECT_NE(error.find("schema version 2"), std::string::npos) << error;
  EXPECT_NE(error.find("unexpected table photos"), std::string::npos) << error;
}

TEST(StoreOpen, AForeignDatabaseAtVersionZeroIsRefusedNotMigratedInto) {
  TempDir dir;
  const std::string path = (dir.path() / "foreign0.db").string();
  {
    std::string error;
    auto db = Db::Open(path, &error);
    ASSERT_TRUE(db->Exec("CREATE TABLE notes (t TEXT);", &error)) << error;
  }
  std::string error;
  EXPECT_EQ(JobStore::Open(path, &error, true), nullptr);
  EXPECT_NE(error.find("unexpected table notes"), std::string::npos) << error;
}

TEST(StoreOpen, ATruncatedFileIsRefused) {
  TempDir dir;
  const std::string path = MakeStore(dir, 20);
  std::filesystem::resize_file(path, static_cast<std::uintmax_t>(PageSize(path)) * 2 + 100);
  std::string error;
  EXPECT_EQ(JobStore::Open(path, &error, true), nullptr) << "a truncated store opened";
  EXPECT_FALSE(error.empty());
}

TEST(StoreLock, ASecondHolderIsRefusedUntilTheFirstLetsGo) {
  TempDir dir;
  const std::string path = (dir.path() / "var" / "jobs.db").string();
  std::string error;
  auto first = StoreLock::Acquire(path, &error);
  ASSERT_NE(first, nullptr) << error;
  EXPECT_EQ(StoreLock::Acquire(path, &error), nullptr);
  EXPECT_NE(error.find("in use by another mcbench serve (pid " + std::to_string(getpid()) + ")"),
            std::string::npos)
      << error;
  first.reset();
  EXPECT_NE(StoreLock::Acquire(path, &error), nullptr) << error;
}

}  // namespace
}  // namespace mcb::serve
