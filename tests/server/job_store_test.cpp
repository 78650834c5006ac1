// The SQLite job store: schema migrations, idempotency, trials counted once, pagination, and
// the batching trial writer. Real temporary database files, no mocks.
#include "serve/job_store.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <set>
#include <thread>
#include <nlohmann/json.hpp>

#include "mcb/runner/result_json.h"
#include "mcb/runner/trial.h"
#include "server_test_support.h"
#include "serve/event_log.h"
#include "serve/json_codec.h"
#include "serve/store_schema.h"
#include "serve/trial_writer.h"

namespace mcb::serve {
namespace {

using testing::TempDir;

NewJob MakeJob(const std::string& name, std::optional<std::string> key = std::nullopt) {
  return NewJob{name, R"({"name":")" + name + R"("})", 10, 1000, std::move(key)};
}

TEST(StoreMigration, NewDatabaseIsAtTheCurrentVersionInWalMode) {
  TempDir dir;
  const std::string path = (dir.path() / "sub" / "dir" / "jobs.db").string();
  std::string error;
  ASSERT_NE(JobStore::Open(path, &error), nullptr) << error;
  auto db = Db::Open(path, &error);
  ASSERT_TRUE(db.has_value()) << error;
  EXPECT_EQ(SchemaVersion(*db), kSchemaVersion);
  Statement mode = db->Prepare("PRAGMA journal_mode");
  ASSERT_TRUE(mode.Step());
  EXPECT_EQ(mode.Text(0), "wal");
}

TEST(StoreMigration, MigratesAVersionOneDatabaseAndKeepsItsJobsAndTrials) {
  TempDir dir;
  const std::string path = (dir.path() / "old.db").string();
  std::string error;
  {
    auto db = Db::Open(path, &error);
    ASSERT_TRUE(db.has_value()) << error;
    ASSERT_TRUE(MigrateSchema(*db, 1, &error)) << error;
    ASSERT_EQ(SchemaVersion(*db), 1);
    ASSERT_TRUE(db->Exec(
        "INSERT INTO jobs (id, seq, name, status, spec, trials_total, trials_done, created_ms) "
        "VALUES ('jold', 1, 'old', 'running', '{}', 4, 1, 5);"
        "INSERT INTO trials VALUES ('jold', 0, 2, '{\"x\":1}');",
        &error))
        << error;
  }
  auto store = JobStore::Open(path, &error);
  ASSERT_NE(store, nullptr) << error;
  auto old = store->Get("jold");
  ASSERT_TRUE(old.has_value());
  EXPECT_EQ(old->status, JobStatus::kRunning);
  EXPECT_EQ(old->trials_done, 1);
  EXPECT_FALSE(old->idempotency_key.has_value());
  EXPECT_EQ(store->LoadTrials("jold").at({0, 2}), "{\"x\":1}");
  // Version 2's column works on the migrated file, and new jobs follow the old ones.
  bool existed = true;
  auto fresh = store->Insert(MakeJob("new", "key-1"), &existed, &error);
  ASSERT_TRUE(fresh.has_value()) << error;
  EXPECT_FALSE(existed);
  EXPECT_EQ(fresh->seq, 2);
  EXPECT_EQ(store->FindByIdempotencyKey("key-1")->id, fresh->id);
  auto db = Db::Open(path, &error);
  EXPECT_EQ(SchemaVersion(*db), kSchemaVersion);
}

// Bit-exact equality, NaN equal to NaN.
void ExpectSameMetrics(const TrialOutcome& got, const TrialOutcome& want) {
  for (int i = 0; i < kMetricCount; ++i)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(got.metrics[i]), std::bit_cast<std::uint64_t>(want.metrics[i]))
        << MetricName(static_cast<Metric>(i));
}

TrialOutcome SomeOutcome() {
  TrialOutcome o;
  for (int i = 0; i < kMetricCount; ++i) o.metrics[i] = (i + 1) / 7.0 + 1e-17 * i;  // full 17 digits
  o.metrics[static_cast<int>(Metric::kHeadingRmse)] = kNaN;
  o.steps = 12;
  return o;
}

TEST(StoreMigration, VersionThreeRewritesPositionalTrialOutcomesByNameBitExactly) {
  TempDir dir;
  const std::string path = (dir.path() / "v2.db").string();
  // Versions 1-2 stored the 13 metrics of their time (the migration's frozen order); metrics
  // added since are absent from a migrated row.
  constexpr int kVersion2Metrics = 13;
  TrialOutcome want = SomeOutcome();
  for (int i = kVersion2Metrics; i < kMetricCount; ++i) want.metrics[static_cast<std::size_t>(i)] = kNaN;
  std::string error;
  {
    auto db = Db::Open(path, &error);
    ASSERT_TRUE(db.has_value()) << error;
    ASSERT_TRUE(MigrateSchema(*db, 2, &error)) << error;
    nlohmann::json m = nlohmann::json::array();  // the positional form of versions 1-2
    for (int i = 0; i < kVersion2Metrics; ++i) {
      const double v = want.metrics[static_cast<std::size_t>(i)];
      m.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
    }
    const std::string old = nlohmann::json{{"m", m}, {"lost", false}, {"diverged", false}, {"steps", 12},
                                           {"particle_steps", 0}, {"wall_s", 0.5}}.dump();
    Statement st = db->Prepare("INSERT INTO trials VALUES ('j', 0, ?, ?)");
    st.Bind(1, std::int64_t{0}).Bind(2, std::string_view(old));
    ASSERT_FALSE(st.Step());
    Statement short_row = db->Prepare("INSERT INTO trials VALUES ('j', 0, 1, '{\"m\":[1,2]}')");
    ASSERT_FALSE(short_row.Step());
  }
  auto store = JobStore::Open(path, &error);
  ASSERT_NE(store, nullptr) << error;
  const auto rows = store->LoadTrials("j");
  ASSERT_EQ(rows.size(), 2u);
  auto got = TrialOutcomeFromJson(rows.at({0, 0}));
  ASSERT_TRUE(got.ok()) << rows.at({0, 0});
  ExpectSameMetrics(*got, want);
  EXPECT_EQ(got->steps, 12u);
  EXPECT_EQ(got->wall_s, 0.5);
  EXPECT_FALSE(TrialOutcomeFromJson(rows.at({0, 1})).ok()) << "not 13 metrics: left alone, run again";
}

TEST(TrialCodec, RoundTripsEveryMetricBitExactlyAndLeavesNaNsOut) {
  const TrialOutcome want = SomeOutcome();
  const std::string text = TrialOutcomeToJson(want);
  EXPECT_NE(text.find("\"position_rmse\":"), std::string::npos) << text;
  EXPECT_EQ(text.find("heading_rmse"), std::string::npos) << text;
  auto got = TrialOutcomeFromJson(text);
  ASSERT_TRUE(got.ok());
  ExpectSameMetrics(*got, want);
}

TEST(TrialCodec, ATrialStoredWithFewerMetricsIsReusedWithTheMissingOneAbsent) {
  TempDir dir;
  const std::string path = (dir.path() / "a.db").string();
  const TrialOutcome full = SomeOutcome();
  std::string error;
  std::string job_id;
  {
    auto store = JobStore::Open(path, &error);
    bool existed = false;
    job_id = store->Insert(MakeJob("a"), &existed, &error)->id;
    // As an older build without rejected_fraction (and with a metric since retired) stored it.
    auto doc = nlohmann::json::parse(TrialOutcomeToJson(full));
    doc["metrics"].erase("rejected_fraction");
    doc["metrics"]["retired_metric"] = 3.5;
    ASSERT_TRUE(store->AppendTrials({{job_id, 0, 0, doc.dump()}}, &error)) << error;
  }
  auto store = JobStore::Open(path, &error);
  ASSERT_NE(store, nullptr) << error;
  auto got = TrialOutcomeFromJson(store->LoadTrials(job_id).at({0, 0}));
  ASSERT_TRUE(got.ok());
  TrialOutcome want = full;
  want.metrics[static_cast<int>(Metric::kRejectedFraction)] = kNaN;
  ExpectSameMetrics(*got, want);
}

TEST(StoreMigration, RefusesADatabaseFromANewerVersion) {
  TempDir dir;
  const std::string path = (dir.path() / "future.db").string();
  std::string error;
  {
    auto db = Db::Open(path, &error);
    ASSERT_TRUE(db->Exec("PRAGMA user_version = 99;", &error));
  }
  EXPECT_EQ(JobStore::Open(path, &error), nullptr);
  EXPECT_NE(error.find("newer"), std::string::npos) << error;
}

TEST(JobStore, IdempotencyKeyReturnsTheExistingJobInsteadOfInserting) {
  TempDir dir;
  std::string error;
  auto store = JobStore::Open((dir.path() / "a.db").string(), &error);
  bool existed = false;
  auto first = store->Insert(MakeJob("a", "k"), &existed, &error);
  ASSERT_TRUE(first.has_value()) << error;
  auto again = store->Insert(MakeJob("b", "k"), &existed, &error);
  ASSERT_TRUE(again.has_value());
  EXPECT_TRUE(existed);
  EXPECT_EQ(again->id, first->id);
  EXPECT_EQ(store->List(std::nullopt, 0, 100).size(), 1u);
}

TEST(JobStore, AppendTrialsCountsATrialWrittenTwiceOnce) {
  TempDir dir;
  std::string error;
  auto store = JobStore::Open((dir.path() / "a.db").string(), &error);
  bool existed = false;
  auto job = store->Insert(MakeJob("a"), &existed, &error);
  ASSERT_TRUE(store->AppendTrials({{job->id, 0, 0, "{}"}, {job->id, 0, 1, "{}"}}, &error)) << error;
  ASSERT_TRUE(store->AppendTrials({{job->id, 0, 1, "{}"}, {job->id, 1, 0, "{}"}}, &error)) << error;
  EXPECT_EQ(store->Get(job->id)->trials_done, 3);
  EXPECT_EQ(store->LoadTrials(job->id).size(), 3u);
}

TEST(JobStore, ListIsNewestFirstFiltersByStatusAndPagesWithoutGaps) {
  TempDir dir;
  std::string error;
  auto store = JobStore::Open((dir.path() / "a.db").string(), &error);
  bool existed = false;
  std::vector<std::string> ids;
  for (int i = 0; i < 5; ++i) ids.push_back(store->Insert(MakeJob("j"), &existed, &error)->id);
  store->Finish(ids[1], JobStatus::kSucceeded, 2000, std::nullopt, "{}", "");
  store->Finish(ids[3], JobStatus::kSucceeded, 2000, std::nullopt, "{}", "");
  auto page1 = store->List(std::nullopt, 0, 2);
  ASSERT_EQ(page1.size(), 2u);
  EXPECT_EQ(page1[0].id, ids[4]);
  auto page2 = store->List(std::nullopt, page1.back().seq, 2);
  auto page3 = store->List(std::nullopt, page2.back().seq, 2);
  std::set<std::string> seen;
  for (const auto* page : {&page1, &page2, &page3})
    for (const auto& j : *page) seen.insert(j.id);
  EXPECT_EQ(seen.size(), 5u);
  EXPECT_EQ(page3.size(), 1u);
  auto done = store->List(JobStatus::kSucceeded, 0, 10);
  ASSERT_EQ(done.size(), 2u);
  EXPECT_EQ(done[0].id, ids[3]);
  EXPECT_TRUE(done[0].has_result);
  EXPECT_EQ(store->CountByStatus().at(JobStatus::kQueued), 3);
}

TEST(JobStore, JobsAndResultsSurviveReopening) {
  TempDir dir;
  const std::string path = (dir.path() / "a.db").string();
  std::string error;
  std::string id;
  {
    auto store = JobStore::Open(path, &error);
    bool existed = false;
    id = store->Insert(MakeJob("a"), &existed, &error)->id;
    store->MarkRunning(id, 1500);
    ASSERT_TRUE(store->AppendTrials({{id, 0, 0, "{}"}}, &error)) << error;
    store->Finish(id, JobStatus::kSucceeded, 2500, std::nullopt, "{\"r\":1}", "a,b\n");
  }
  auto store = JobStore::Open(path, &error);
  auto job = store->Get(id);
  ASSERT_TRUE(job.has_value());
  EXPECT_EQ(job->status, JobStatus::kSucceeded);
  EXPECT_EQ(job->started_ms, 1500);
  EXPECT_EQ(job->finished_ms, 2500);
  EXPECT_EQ(store->ResultJson(id), "{\"r\":1}");
  EXPECT_EQ(store->ResultCsv(id), "a,b\n");
  EXPECT_TRUE(store->Unfinished().empty());
  EXPECT_TRUE(store->LoadTrials(id).empty());  // the result holds them now
  EXPECT_EQ(job->trials_done, 1);
}

TEST(TrialWriter, FlushCommitsEveryTrialAddedBeforeIt) {
  TempDir dir;
  std::string error;
  auto store = JobStore::Open((dir.path() / "a.db").string(), &error);
  bool existed = false;
  auto job = store->Insert(MakeJob("a"), &existed, &error);
  EventLog log(nullptr);
  TrialWriter writer(*store, log, std::chrono::milliseconds(10000), 1000000);  // never by itself
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 50; ++i) writer.Add({job->id, t, i, "{}"});
    });
  for (auto& th : threads) th.join();
  writer.Flush();
  EXPECT_EQ(store->Get(job->id)->trials_done, 200);
}

TEST(JsonCodec, SpecErrorsMapToTheDocumentedStatusCodes) {
  EXPECT_EQ(FromSpecError({"line 1, column 2", "malformed JSON: x", "malformed_json"}).status, 400);
  EXPECT_EQ(FromSpecError({"", "spec is 9 bytes; the limit is 8", "too_large"}).status, 413);
  const HttpError sweep = FromSpecError({"/trials", "too many", "too_large"});
  EXPECT_EQ(sweep.status, 422);
  EXPECT_EQ(sweep.field, "/trials");
  EXPECT_EQ(FromSpecError({"/filter/type", "unknown"}).status, 422);
  const auto body = nlohmann::json::parse(ErrorBody(FromSpecError({"/a", "bad"})));
  EXPECT_EQ(body["error"]["code"], "invalid_spec");
  EXPECT_EQ(body["error"]["field"], "/a");
  EXPECT_EQ(body["error"]["message"], "bad");
}

// The queue's live state of a job outlives the store's final write by a moment (the transition's
// log line, a retried write's error being cleared): a job the store holds as finished shows none
// of it. Seen once under load: "succeeded" with the full-disk store_error still set.
TEST(JsonCodec, AFinishedJobShowsNoLiveStateLeftFromItsLastMoment) {
  LiveProgress live;
  live.trials_done = 3;
  live.trials_total = 4;
  live.worker_pid = 4242;
  live.cancel_requested = true;
  live.store_error = "the store refused finish: database or disk is full; retrying (attempt 2)";
  JobRecord job;
  job.id = "j1";
  job.trials_total = 4;
  job.trials_done = 4;
  job.status = JobStatus::kRunning;
  const auto running = JobToJson(job, live);
  EXPECT_EQ(running["store_error"], *live.store_error);
  EXPECT_EQ(running["worker_pid"], 4242);
  EXPECT_EQ(running["progress"]["trials_done"], 3);
  for (JobStatus finished : {JobStatus::kSucceeded, JobStatus::kFailed, JobStatus::kCancelled}) {
    job.status = finished;
    const auto shown = JobToJson(job, live);
    EXPECT_TRUE(shown["store_error"].is_null()) << shown.dump();
    EXPECT_TRUE(shown["worker_pid"].is_null()) << shown.dump();
    EXPECT_EQ(shown["cancel_requested"], false) << shown.dump();
    EXPECT_EQ(shown["progress"]["trials_done"], 4) << shown.dump();
  }
}

}  // namespace
}  // namespace mcb::serve
