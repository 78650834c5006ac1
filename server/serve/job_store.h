#pragma once
// The service's durable state in one SQLite file (WAL mode): every accepted job, its status,
// timestamps and progress, every finished trial's outcome, and the final result. An accepted
// job is written before the client hears 202, so it survives any crash; trials are appended in
// batches by TrialWriter and are what a resumed job reuses.
//
// Thread-safe: one connection behind a mutex (the store is small and SQLite serialises writes
// anyway). Failures of the database itself (disk full, corruption) are returned as text.
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "serve/sqlite_db.h"

namespace mcb::serve {

enum class JobStatus { kQueued, kRunning, kSucceeded, kFailed, kCancelled };
inline constexpr JobStatus kAllStatuses[] = {JobStatus::kQueued, JobStatus::kRunning,
                                             JobStatus::kSucceeded, JobStatus::kFailed,
                                             JobStatus::kCancelled};

std::string_view StatusName(JobStatus s);  // "queued", ...
std::optional<JobStatus> StatusFromName(std::string_view name);
inline bool IsFinished(JobStatus s) {
  return s == JobStatus::kSucceeded || s == JobStatus::kFailed || s == JobStatus::kCancelled;
}

struct JobRecord {
  std::string id;
  std::int64_t seq = 0;  // submission order, 1, 2, ...
  std::string name;
  JobStatus status = JobStatus::kQueued;
  std::string spec;  // normalised spec JSON (JobPlan::spec_json)
  std::int64_t trials_total = 0;
  std::int64_t trials_done = 0;  // trials persisted so far
  std::int64_t created_ms = 0;   // Unix ms, UTC
  std::optional<std::int64_t> started_ms, finished_ms;
  std::optional<std::string> error;
  std::optional<std::string> idempotency_key;
  bool has_result = false;
  std::string executor = "local";  // what ran (or runs) it: "local" or "slurm" (schema 4)
};

struct NewJob {
  std::string name;
  std::string spec;
  std::int64_t trials_total = 0;
  std::int64_t created_ms = 0;
  std::optional<std::string> idempotency_key;
};

struct TrialRow {
  std::string job_id;
  std::int64_t point = 0;
  std::int64_t trial = 0;
  std::string outcome_json;  // TrialOutcomeToJson: metrics by name (store_schema.h, version 3)
};

class JobStore {
 public:
  // Opens or creates the database (and its directory), enables WAL and migrates the schema to
  // kSchemaVersion. nullptr with *error set on failure. The tables must be those of the file's
  // user_version (CheckSchema), so a foreign or half-dropped database is refused, never served
  // as empty; `check_integrity` also runs PRAGMA quick_check first (the service does, at start).
  static std::unique_ptr<JobStore> Open(const std::string& path, std::string* error,
                                        bool check_integrity = false);

  // Inserts a queued job with a fresh id. When `job.idempotency_key` names an existing job,
  // nothing is inserted and that job is returned with *existed = true.
  std::optional<JobRecord> Insert(const NewJob& job, bool* existed, std::string* error);
  std::optional<JobRecord> Get(const std::string& id);
  std::optional<JobRecord> FindByIdempotencyKey(const std::string& key);
  // Newest first: jobs with seq < before_seq (0: no bound), optionally of one status.
  std::vector<JobRecord> List(std::optional<JobStatus> status, std::int64_t before_seq, int limit);
  // Queued and running jobs, oldest first (what a restarted service must finish).
  std::vector<JobRecord> Unfinished();
  std::map<JobStatus, std::int64_t> CountByStatus();

  // Writes return false (with *db_error set when given) when the database refused them (disk
  // full, I/O error, locked): the caller decides to retry (job_queue.cpp, store_retry.h).
  bool MarkRunning(const std::string& id, std::int64_t now_ms,
                   std::string* db_error = nullptr);  // keeps an earlier started_ms
  bool MarkQueued(const std::string& id, std::string* db_error = nullptr);
  // A terminal transition; result texts may be empty (no result). The job's trial rows are
  // deleted with it (the result holds every trial; trials_done keeps the count).
  bool Finish(const std::string& id, JobStatus status, std::int64_t now_ms,
              const std::optional<std::string>& error, const std::string& result_json,
              const std::string& result_csv, std::string* db_error = nullptr);
  // Copies the WAL into the database and truncates it (PRAGMA wal_checkpoint(TRUNCATE)), so
  // the space the WAL held is free again; a retry after a full disk starts with this.
  bool Checkpoint(std::string* db_error = nullptr);

  // Appends finished trials in one transaction and bumps each job's trials_done by the rows
  // actually added (a trial written twice counts once).
  bool AppendTrials(const std::vector<TrialRow>& rows, std::string* error);
  // Every stored trial of a job: (point, trial) -> outcome JSON.
  std::map<std::pair<std::int64_t, std::int64_t>, std::string> LoadTrials(const std::string& id);

  // Retention (retention.h). Deletes one finished job with its trials and result; false when
  // it is not finished or not there.
  bool Purge(const std::string& id, std::string* db_error = nullptr);
  // Deletes the finished jobs that finished before `finished_before_ms` (0: no age bound) and
  // the oldest finished jobs beyond `keep_finished` in all (0: no count bound). Returns how
  // many went, or -1 with *db_error.
  std::int64_t PurgeFinished(std::int64_t finished_before_ms, std::int64_t keep_finished,
                             std::string* db_error);
  // Gives the pages of deleted rows back to the file system: PRAGMA incremental_vacuum when
  // the database has auto_vacuum=INCREMENTAL (every store created since retention), else a
  // VACUUM once more than a quarter of the file is free pages. Returns the pages released.
  std::int64_t ReclaimSpace(std::string* db_error);

  std::optional<std::string> ResultJson(const std::string& id);
  std::optional<std::string> ResultCsv(const std::string& id);

 private:
  explicit JobStore(Db db);
  std::optional<JobRecord> GetLocked(const std::string& id);
  std::optional<std::string> ResultColumn(const std::string& id, const char* column);

  std::mutex mutex_;
  Db db_;
  std::mt19937_64 id_bits_;  // job ids only (not a simulation stream)
};

}  // namespace mcb::serve
