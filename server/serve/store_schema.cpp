// Schema migrations, versioned with PRAGMA user_version (https://sqlite.org/pragma.html#pragma_user_version).
#include "serve/store_schema.h"

#include <array>

namespace mcb::serve {
namespace {

// kMigrations[v - 1] takes the schema from version v - 1 to v. Append only: never edit a
// migration that has shipped.
constexpr std::array<const char*, kSchemaVersion> kMigrations = {
    // 1: jobs and per-trial outcomes. Times are Unix milliseconds (UTC).
    R"sql(
CREATE TABLE jobs (
  id            TEXT PRIMARY KEY,
  seq           INTEGER NOT NULL UNIQUE,
  name          TEXT NOT NULL,
  status        TEXT NOT NULL,
  spec          TEXT NOT NULL,
  trials_total  INTEGER NOT NULL,
  trials_done   INTEGER NOT NULL DEFAULT 0,
  created_ms    INTEGER NOT NULL,
  started_ms    INTEGER,
  finished_ms   INTEGER,
  error         TEXT,
  result_json   TEXT,
  result_csv    TEXT
);
CREATE TABLE trials (
  job_id   TEXT NOT NULL,
  point    INTEGER NOT NULL,
  trial    INTEGER NOT NULL,
  outcome  TEXT NOT NULL,
  PRIMARY KEY (job_id, point, trial)
) WITHOUT ROWID;
)sql",
    // 2: idempotent submission and listing by status.
    R"sql(
ALTER TABLE jobs ADD COLUMN idempotency_key TEXT;
CREATE UNIQUE INDEX jobs_idempotency_key ON jobs(idempotency_key) WHERE idempotency_key IS NOT NULL;
CREATE INDEX jobs_status_seq ON jobs(status, seq);
)sql",
};

}  // namespace

int SchemaVersion(const Db& db) {
  Statement st = db.Prepare("PRAGMA user_version");
  return st.Step() ? static_cast<int>(st.Int(0)) : 0;
}

bool MigrateSchema(const Db& db, int target, std::string* error) {
  if (target < 1 || target > kSchemaVersion) {
    *error = "unknown schema version " + std::to_string(target);
    return false;
  }
  const int current = SchemaVersion(db);
  if (current > target) {
    *error = "database schema version " + std::to_string(current) +
             " is newer than this mcbench supports (" + std::to_string(target) + ")";
    return false;
  }
  for (int v = current + 1; v <= target; ++v) {
    std::string sql = std::string("BEGIN IMMEDIATE;\n") + kMigrations[static_cast<std::size_t>(v - 1)] +
                      "PRAGMA user_version = " + std::to_string(v) + ";\nCOMMIT;";
    if (!db.Exec(sql, error)) {
      std::string ignored;
      db.Exec("ROLLBACK;", &ignored);
      *error = "migration to schema version " + std::to_string(v) + " failed: " + *error;
      return false;
    }
  }
  return true;
}

}  // namespace mcb::serve
