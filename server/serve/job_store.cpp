// SQLite job store. WAL journaling lets readers (GET requests) proceed while the writer
// appends trials (https://sqlite.org/wal.html); synchronous=NORMAL in WAL mode keeps every
// committed transaction across a process crash (only an OS crash can lose the last commits).
#include "serve/job_store.h"

#include <cstdio>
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

std::unique_ptr<JobStore> JobStore::Open(const std::string& path, std::string* error) {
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
  {
    Statement wal = db->Prepare("PRAGMA journal_mode=WAL");
    if (!wal.Step() || wal.Text(0) != "wal") {
      *error = "cannot enable WAL mode on " + path + ": " + db->LastError();
      return nullptr;
    }
  }  // finalised here: an open statement would block the migrations' COMMIT
  if (!db->Exec("PRAGMA synchronous=NORMAL; PRAGMA foreign_keys=ON;", error)) return nullptr;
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

bool JobStore::MarkRunning(const std::string& id, std::int64_t now_ms) {
  std::lock_guard lock(mutex_);
  Statement st = db_.Prepare(
      "UPDATE jobs SET status = 'running', started_ms = COALESCE(started_ms, ?) WHERE id = ?");
  st.Bind(1, now_ms).Bind(2, std::string_view(id));
  return st.Run();
}

bool JobStore::MarkQueued(const std::string& id) {
  std::lock_guard lock(mutex_);
  Statement st = db_.Prepare("UPDATE jobs SET status = 'queued' WHERE id = ?");
  st.Bind(1, std::string_view(id));
  return st.Run();
}

bool JobStore::Finish(const std::string& id, JobStatus status, std::int64_t now_ms,
                      const std::optional<std::string>& error, const std::string& result_json,
                      const std::string& result_csv) {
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
  std::string db_error;
  if (!db_.Exec("BEGIN IMMEDIATE", &db_error)) return false;
  Statement drop = db_.Prepare("DELETE FROM trials WHERE job_id = ?");
  drop.Bind(1, std::string_view(id));
  if (!st.Run() || !drop.Run()) {
    db_.Exec("ROLLBACK", &db_error);
    return false;
  }
  return db_.Exec("COMMIT", &db_error);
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
    bump.Run();
  }
  return db_.Exec("COMMIT", error);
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
