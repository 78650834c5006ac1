// SQLite job store. WAL journaling lets readers (GET requests) proceed while the writer
// appends trials (https://sqlite.org/wal.html); synchronous=NORMAL in WAL mode keeps every
// committed transaction across a process crash (only an OS crash can lose the last commits).
#include "serve/job_store.h"

#include <cstdio>
#include <algorithm>
#include <filesystem>

#include "serve/store_schema.h"

namespace mcb::serve {
namespace {

constexpr const char* kJobColumns =
    "id, seq, name, status, spec, trials_total, trials_done, created_ms, started_ms, "
    "finished_ms, error, idempotency_key, result_json IS NOT NULL, executor";

JobRecord ReadJob(const Statement& st) {
  JobRecord r;
  r.id = st.Text(0);
  r.seq = st.Int(1);
  r.name = st.Text(2);
  r.status = StatusFromName(st.Text(3)).value_or(JobStatus::kFailed);
  r.spec = st.Text(4);
  r.trials_total = st.Int(5);
  r.trials_done = st.Int(6);
  r.created_ms = st.Int(7);
  r.started_ms = st.OptInt(8);
  r.finished_ms = st.OptInt(9);
  r.error = st.OptText(10);
  r.idempotency_key = st.OptText(11);
  r.has_result = st.Int(12) != 0;
  r.executor = st.Text(13);
  return r;
}

}  // namespace

std::string_view StatusName(JobStatus s) {
  switch (s) {
    case JobStatus::kQueued: return "queued";
    case JobStatus::kRunning: return "running";
    case JobStatus::kSucceeded: return "succeeded";
    case JobStatus::kFailed: return "failed";
    case JobStatus::kCancelled: return "cancelled";
  }
  return "failed";
}

std::optional<JobStatus> StatusFromName(std::string_view name) {
  for (JobStatus s : kAllStatuses)
    if (StatusName(s) == name) return s;
  return std::nullopt;
}

JobStore::JobStore(Db db) : db_(std::move(db)), id_bits_(std::random_device{}()) {}

std::unique_ptr<JobStore> JobStore::Open(const std::string& path, std::string* error,
                                         bool check_integrity) {
  const std::filesystem::path file(path);
  if (file.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
    if (ec) {
      *error = "cannot create directory " + file.parent_path().string() + ": " + ec.message();
      return nullptr;
    }
  }
  auto db = Db::Open(path, error);
  if (!db) return nullptr;
  if (check_integrity && !CheckIntegrity(*db, error)) {
    *error = path + ": " + *error + "; restore it from a backup or move it away";
    return nullptr;
  }
  if (!CheckSchema(*db, error)) {
    *error = path + ": " + *error + "; refusing to use it";
    return nullptr;
  }
  {
    Statement wal = db->Prepare("PRAGMA journal_mode=WAL");
    if (!wal.Step() || wal.Text(0) != "wal") {
      *error = "cannot enable WAL mode on " + path + ": " + db->LastError();
      return nullptr;
    }
  }  // finalised here: an open statement would block the migrations' COMMIT
  if (!db->Exec("PRAGMA synchronous=NORMAL; PRAGMA foreign_keys=ON;", error)) return nullptr;
  // Only before the first table exists can a database choose incremental vacuum for free.
  if (SchemaVersion(*db) == 0 && !db->Exec("PRAGMA auto_vacuum=INCREMENTAL;", error)) return nullptr;
  if (!MigrateSchema(*db, kSchemaVersion, error)) {
    *error = path + ": " + *error;
    return nullptr;
  }
  return std::unique_ptr<JobStore>(new JobStore(std::move(*db)));
}

std::optional<JobRecord> JobStore::GetLocked(const std::string& id) {
  Statement st = db_.Prepare(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = ?");
  st.Bind(1, std::string_view(id));
  if (!st.Step()) return std::nullopt;
  return ReadJob(st);
}

std::optional<JobRecord> JobStore::Get(const std::string& id) {
  std::lock_guard lock(mutex_);
  return GetLocked(id);
}

std::optional<JobRecord> JobStore::FindByIdempotencyKey(const std::string& key) {
  std::lock_guard lock(mutex_);
  Statement st =
      db_.Prepare(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE idempotency_key = ?");
  st.Bind(1, std::string_view(key));
  if (!st.Step()) return std::nullopt;
  return ReadJob(st);
}

std::optional<JobRecord> JobStore::Insert(const NewJob& job, bool* existed, std::string* error) {
  std::lock_guard lock(mutex_);
  *existed = false;
  if (job.idempotency_key) {
    Statement st = db_.Prepare("SELECT id FROM jobs WHERE idempotency_key = ?");
    st.Bind(1, std::string_view(*job.idempotency_key));
    if (st.Step()) {
      *existed = true;
      return GetLocked(st.Text(0));
    }
  }
  char id[24];
  std::snprintf(id, sizeof id, "j%016llx", static_cast<unsigned long long>(id_bits_()));
  Statement st = db_.Prepare(
      "INSERT INTO jobs (id, seq, name, status, spec, trials_total, created_ms, idempotency_key) "
      "VALUES (?, (SELECT COALESCE(MAX(seq), 0) + 1 FROM jobs), ?, 'queued', ?, ?, ?, ?)");
  st.Bind(1, std::string_view(id)).Bind(2, std::string_view(job.name)).Bind(3, std::string_view(job.spec));
  st.Bind(4, job.trials_total).Bind(5, job.created_ms).Bind(6, job.idempotency_key);
  if (!st.Run()) {
    *error = "cannot store the job: " + st.error();
    return std::nullopt;
  }
  return GetLocked(id);
}

std::vector<JobRecord> JobStore::List(std::optional<JobStatus> status, std::int64_t before_seq,
                                      int limit) {
  std::lock_guard lock(mutex_);
  std::string sql = std::string("SELECT ") + kJobColumns + " FROM jobs WHERE seq < ?";
  if (status) sql += " AND status = ?";
  sql += " ORDER BY seq DESC LIMIT ?";
  Statement st = db_.Prepare(sql);
  int i = 1;
  st.Bind(i++, before_seq > 0 ? before_seq : INT64_MAX);
  if (status) st.Bind(i++, StatusName(*status));
  st.Bind(i, static_cast<std::int64_t>(limit));
  std::vector<JobRecord> out;
  while (st.Step()) out.push_back(ReadJob(st));
  return out;
}

std::vector<JobRecord> JobStore::Unfinished() {
  std::lock_guard lock(mutex_);
  Statement st = db_.Prepare(std::string("SELECT ") + kJobColumns +
                             " FROM jobs WHERE status IN ('queued', 'running') ORDER BY seq");
  std::vector<JobRecord> out;
  while (st.Step()) out.push_back(ReadJob(st));
  return out;
}

std::map<JobStatus, std::int64_t> JobStore::CountByStatus() {
  std::lock_guard lock(mutex_);
  std::map<JobStatus, std::int64_t> counts;
  for (JobStatus s : kAllStatuses) counts[s] = 0;
  Statement st = db_.Prepare("SELECT status, COUNT(*) FROM jobs GROUP BY status");
  while (st.Step())
    if (auto s = StatusFromName(st.Text(0))) counts[*s] = st.Int(1);
  return counts;
}

namespace {

// Runs a prepared write; false with *db_error (when given) naming SQLite's complaint.
bool RunWrite(const Db& db, Statement& st, std::string* db_error) {
  if (st.ok() && st.Run()) return true;
  if (db_error) *db_error = st.ok() ? st.error() : db.LastError();
  return false;
}

}  // namespace

bool JobStore::MarkRunning(const std::string& id, std::int64_t now_ms, std::string* db_error) {
  std::lock_guard lock(mutex_);
  Statement st = db_.Prepare(
      "UPDATE jobs SET status = 'running', started_ms = COALESCE(started_ms, ?) WHERE id = ?");
  st.Bind(1, now_ms).Bind(2, std::string_view(id));
  return RunWrite(db_, st, db_error);
}

bool JobStore::MarkQueued(const std::string& id, std::string* db_error) {
  std::lock_guard lock(mutex_);
  Statement st = db_.Prepare("UPDATE jobs SET status = 'queued' WHERE id = ?");
  st.Bind(1, std::string_view(id));
  return RunWrite(db_, st, db_error);
}

bool JobStore::Checkpoint(std::string* db_error) {
  std::lock_guard lock(mutex_);
  std::string error;
  if (db_.Exec("PRAGMA wal_checkpoint(TRUNCATE)", &error)) return true;
  if (db_error) *db_error = error;
  return false;
}

bool JobStore::Finish(const std::string& id, JobStatus status, std::int64_t now_ms,
                      const std::optional<std::string>& error, const std::string& result_json,
                      const std::string& result_csv, std::string* db_error) {
  std::lock_guard lock(mutex_);
  Statement st = db_.Prepare(
      "UPDATE jobs SET status = ?, finished_ms = ?, error = ?, result_json = ?, result_csv = ? "
      "WHERE id = ?");
  st.Bind(1, StatusName(status)).Bind(2, now_ms).Bind(3, error);
  if (result_json.empty()) {
    st.BindNull(4).BindNull(5);
  } else {
    st.Bind(4, std::string_view(result_json)).Bind(5, std::string_view(result_csv));
  }
  st.Bind(6, std::string_view(id));
  std::string message;
  if (!db_.Exec("BEGIN IMMEDIATE", &message)) {
    if (db_error) *db_error = message;
    return false;
  }
  Statement drop = db_.Prepare("DELETE FROM trials WHERE job_id = ?");
  drop.Bind(1, std::string_view(id));
  if (RunWrite(db_, st, &message) && RunWrite(db_, drop, &message) && db_.Exec("COMMIT", &message))
    return true;
  if (db_error) *db_error = message;
  // A failed COMMIT (disk full) can leave the transaction open: end it, or every later write
  // on this connection would fail too.
  std::string ignored;
  if (sqlite3_get_autocommit(db_.handle()) == 0) db_.Exec("ROLLBACK", &ignored);
  return false;
}

bool JobStore::AppendTrials(const std::vector<TrialRow>& rows, std::string* error) {
  if (rows.empty()) return true;
  std::lock_guard lock(mutex_);
  if (!db_.Exec("BEGIN IMMEDIATE", error)) return false;
  Statement insert = db_.Prepare(
      "INSERT OR IGNORE INTO trials (job_id, point, trial, outcome) VALUES (?, ?, ?, ?)");
  Statement bump = db_.Prepare("UPDATE jobs SET trials_done = trials_done + 1 WHERE id = ?");
  for (const TrialRow& r : rows) {
    insert.Reset();
    insert.Bind(1, std::string_view(r.job_id)).Bind(2, r.point).Bind(3, r.trial);
    insert.Bind(4, std::string_view(r.outcome_json));
    if (!insert.Run()) {
      *error = "cannot store trials: " + insert.error();
      std::string ignored;
      db_.Exec("ROLLBACK", &ignored);
      return false;
    }
    if (db_.Changes() == 0) continue;
    bump.Reset();
    bump.Bind(1, std::string_view(r.job_id));
    if (!bump.Run()) {
      *error = "cannot store trials: " + bump.error();
      std::string ignored;
      db_.Exec("ROLLBACK", &ignored);
      return false;
    }
  }
  if (db_.Exec("COMMIT", error)) return true;
  std::string ignored;
  if (sqlite3_get_autocommit(db_.handle()) == 0) db_.Exec("ROLLBACK", &ignored);
  return false;
}

std::map<std::pair<std::int64_t, std::int64_t>, std::string> JobStore::LoadTrials(
    const std::string& id) {
  std::lock_guard lock(mutex_);
  Statement st = db_.Prepare("SELECT point, trial, outcome FROM trials WHERE job_id = ?");
  st.Bind(1, std::string_view(id));
  std::map<std::pair<std::int64_t, std::int64_t>, std::string> out;
  while (st.Step()) out[{st.Int(0), st.Int(1)}] = st.Text(2);
  return out;
}

bool JobStore::Purge(const std::string& id, std::string* db_error) {
  std::lock_guard lock(mutex_);
  std::string message;
  if (!db_.Exec("BEGIN IMMEDIATE", &message)) {
    if (db_error) *db_error = message;
    return false;
  }
  Statement drop_trials = db_.Prepare("DELETE FROM trials WHERE job_id = ?");
  drop_trials.Bind(1, std::string_view(id));
  Statement drop_job = db_.Prepare(
      "DELETE FROM jobs WHERE id = ? AND status IN ('succeeded', 'failed', 'cancelled')");
  drop_job.Bind(1, std::string_view(id));
  bool ok = RunWrite(db_, drop_job, &message);
  const bool deleted = ok && db_.Changes() > 0;
  ok = ok && (!deleted || RunWrite(db_, drop_trials, &message));
  if (ok && deleted && db_.Exec("COMMIT", &message)) return true;
  std::string ignored;
  if (sqlite3_get_autocommit(db_.handle()) == 0) db_.Exec("ROLLBACK", &ignored);
  if (db_error) *db_error = ok ? "job " + id + " is not a finished job in the store" : message;
  return false;
}

std::int64_t JobStore::PurgeFinished(std::int64_t finished_before_ms, std::int64_t keep_finished,
                                     std::string* db_error) {
  std::lock_guard lock(mutex_);
  // The doomed ids first, then their trials (a finished job has none left, but a crash
  // between Finish's two statements cannot happen: they share a transaction) and rows.
  Statement st = db_.Prepare(
      "SELECT id FROM jobs WHERE status IN ('succeeded', 'failed', 'cancelled') AND "
      "((? > 0 AND finished_ms < ?) OR "
      " (? > 0 AND seq <= (SELECT seq FROM jobs WHERE status IN ('succeeded', 'failed', 'cancelled') "
      "                    ORDER BY seq DESC LIMIT 1 OFFSET ?)))");
  st.Bind(1, finished_before_ms).Bind(2, finished_before_ms).Bind(3, keep_finished);
  st.Bind(4, keep_finished);
  std::vector<std::string> ids;
  while (st.Step()) ids.push_back(st.Text(0));
  if (!st.error().empty()) {
    *db_error = st.error();
    return -1;
  }
  std::string message;
  if (!db_.Exec("BEGIN IMMEDIATE", &message)) {
    *db_error = message;
    return -1;
  }
  Statement drop_trials = db_.Prepare("DELETE FROM trials WHERE job_id = ?");
  Statement drop_job = db_.Prepare("DELETE FROM jobs WHERE id = ?");
  for (const std::string& id : ids) {
    drop_trials.Reset();
    drop_trials.Bind(1, std::string_view(id));
    drop_job.Reset();
    drop_job.Bind(1, std::string_view(id));
    if (!RunWrite(db_, drop_trials, &message) || !RunWrite(db_, drop_job, &message)) break;
  }
  if (message.empty() && db_.Exec("COMMIT", &message)) return static_cast<std::int64_t>(ids.size());
  std::string ignored;
  if (sqlite3_get_autocommit(db_.handle()) == 0) db_.Exec("ROLLBACK", &ignored);
  *db_error = message;
  return -1;
}

std::int64_t JobStore::ReclaimSpace(std::string* db_error) {
  std::lock_guard lock(mutex_);
  auto pragma = [&](const char* name) {
    Statement st = db_.Prepare(std::string("PRAGMA ") + name);
    return st.Step() ? st.Int(0) : -1;
  };
  const std::int64_t free_before = pragma("freelist_count");
  if (free_before <= 0) return 0;
  std::string sql;
  if (pragma("auto_vacuum") == 2) {
    sql = "PRAGMA incremental_vacuum";
  } else if (free_before * 4 > pragma("page_count")) {
    sql = "VACUUM";
  } else {
    return 0;
  }
  std::string message;
  // incremental_vacuum returns no rows but must be stepped to the end: Exec does that.
  if (!db_.Exec(sql, &message)) {
    *db_error = message;
    return -1;
  }
  db_.Exec("PRAGMA wal_checkpoint(TRUNCATE)", &message);
  return free_before - std::max<std::int64_t>(0, pragma("freelist_count"));
}

std::optional<std::string> JobStore::ResultColumn(const std::string& id, const char* column) {
  std::lock_guard lock(mutex_);
  Statement st = db_.Prepare(std::string("SELECT ") + column + " FROM jobs WHERE id = ?");
  st.Bind(1, std::string_view(id));
  if (!st.Step()) return std::nullopt;
  return st.OptText(0);
}

std::optional<std::string> JobStore::ResultJson(const std::string& id) {
  return ResultColumn(id, "result_json");
}

std::optional<std::string> JobStore::ResultCsv(const std::string& id) {
  return ResultColumn(id, "result_csv");
}

}  // namespace mcb::serve
