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
    // 3: trial outcomes name their metrics. The names are those of schema versions 1-2, in
    // their positional order (frozen here: never the current metric table). `->` keeps each
    // number's JSON text, so values stay bit-exact (json_each's value is rounded to 15 digits).
    R"sql(
UPDATE trials SET outcome = json_set(json_remove(outcome, '$.m'), '$.metrics', json((
  SELECT json_group_object(n.column2, json(trials.outcome -> ('$.m[' || e.key || ']')))
  FROM json_each(trials.outcome, '$.m') AS e
  JOIN (VALUES (0, 'position_rmse'), (1, 'position_mae'), (2, 'position_p95'), (3, 'position_max'),
               (4, 'heading_rmse'), (5, 'nees_mean'), (6, 'nees_in95'), (7, 'nis_mean'), (8, 'lost'),
               (9, 'converged_step'), (10, 'resamples'), (11, 'ess_mean'), (12, 'rejected_fraction')) AS n
    ON n.column1 = e.key
  WHERE e.type IN ('integer', 'real'))))
WHERE CASE WHEN json_valid(outcome)
           THEN json_type(outcome, '$.m') = 'array' AND json_array_length(outcome, '$.m') = 13
           ELSE 0 END;
)sql",
    // 4: the executor of each job and the Slurm arrays the slurm executor submitted.
    R"sql(
ALTER TABLE jobs ADD COLUMN executor TEXT NOT NULL DEFAULT 'local';
CREATE TABLE slurm_arrays (
  job_id        TEXT NOT NULL,
  array_id      TEXT NOT NULL,
  shard_count   INTEGER NOT NULL,
  indices       TEXT NOT NULL,
  work_dir      TEXT NOT NULL,
  submitted_ms  INTEGER NOT NULL,
  PRIMARY KEY (job_id, array_id)
) WITHOUT ROWID;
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
