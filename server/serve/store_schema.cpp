// Schema migrations, versioned with PRAGMA user_version (https://sqlite.org/pragma.html#pragma_user_version).
#include "serve/store_schema.h"

#include <array>
#include <optional>
#include <set>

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

// One line per schema object and column: "table jobs: id TEXT notnull=0 pk=1", "index ...".
// nullopt with *error when the schema cannot be read.
std::optional<std::set<std::string>> SchemaLines(const Db& db, std::string* error) {
  Statement st = db.Prepare(
      "SELECT m.type, m.name, m.tbl_name, p.name, p.type, p.\"notnull\", p.pk "
      "FROM sqlite_master AS m LEFT JOIN pragma_table_info(m.name) AS p "
      "WHERE m.name NOT LIKE 'sqlite_%'");
  if (!st.ok()) {
    *error = "cannot read the schema: " + db.LastError();
    return std::nullopt;
  }
  std::set<std::string> lines;
  while (st.Step()) {
    std::string line = st.Text(0) + " " + st.Text(1) + " on " + st.Text(2);
    if (!st.IsNull(3))
      line += ": column " + st.Text(3) + " " + st.Text(4) + (st.Int(5) ? " NOT NULL" : "") +
              (st.Int(6) ? " PRIMARY KEY" : "");
    lines.insert(line);
  }
  if (!st.error().empty()) {
    *error = "cannot read the schema: " + st.error();
    return std::nullopt;
  }
  return lines;
}

}  // namespace

bool CheckSchema(const Db& db, std::string* error) {
  const int version = SchemaVersion(db);
  if (version < 0 || version > kSchemaVersion) return true;  // MigrateSchema refuses it
  auto actual = SchemaLines(db, error);
  if (!actual) return false;
  auto reference = Db::Open(":memory:", error);
  if (!reference) return false;
  if (version > 0 && !MigrateSchema(*reference, version, error)) return false;
  auto expected = SchemaLines(*reference, error);
  if (!expected) return false;
  if (*actual == *expected) return true;
  // Whole objects first ("missing table jobs"), then columns of the objects both have.
  auto object_of = [](const std::string& line) { return line.substr(0, line.find(" on ")); };
  std::set<std::string> expected_objects, actual_objects;
  for (const std::string& line : *expected) expected_objects.insert(object_of(line));
  for (const std::string& line : *actual) actual_objects.insert(object_of(line));
  std::string missing, extra, columns;
  auto add = [](std::string& list, const std::string& item) {
    list += (list.empty() ? "" : ", ") + item;
  };
  for (const std::string& o : expected_objects)
    if (!actual_objects.count(o)) add(missing, o);
  for (const std::string& o : actual_objects)
    if (!expected_objects.count(o)) add(extra, o);
  for (const std::string& line : *expected)
    if (actual_objects.count(object_of(line)) && !actual->count(line)) add(columns, "no " + line);
  for (const std::string& line : *actual)
    if (expected_objects.count(object_of(line)) && !expected->count(line)) add(columns, "extra " + line);
  std::string what;
  for (const std::string& part : {missing.empty() ? "" : "missing " + missing,
                                  extra.empty() ? "" : "unexpected " + extra, columns})
    if (!part.empty()) what += (what.empty() ? "" : "; ") + part;
  *error = "not an mcbench job store at schema version " + std::to_string(version) +
           " (PRAGMA user_version): " + what;
  if (error->size() > 600) *error = error->substr(0, 600) + "...";
  return false;
}

bool CheckIntegrity(const Db& db, std::string* error) {
  Statement st = db.Prepare("PRAGMA quick_check(5)");
  if (!st.ok()) {
    *error = "integrity check failed: " + db.LastError();
    return false;
  }
  std::string findings;
  while (st.Step()) findings += (findings.empty() ? "" : "; ") + st.Text(0);
  if (!st.error().empty()) {
    *error = "integrity check failed: " + st.error();
    return false;
  }
  if (findings == "ok") return true;
  *error = "the database is damaged (PRAGMA quick_check: " + findings + ")";
  return false;
}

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
