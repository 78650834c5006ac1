#pragma once
// The job store's schema and its migrations. The version lives in PRAGMA user_version; each
// migration takes version v-1 to v inside one transaction, so a database is always at a whole
// version. Opening a database newer than this binary knows is refused (never downgraded).
//
// Version history:
//   1  jobs (one row per submitted job: spec, status, timestamps, progress, result) and
//      trials (one row per finished (job, point, trial): the outcome as JSON, exact).
//   2  jobs.idempotency_key (unique when set) and an index for listing by status.
//   3  trials.outcome names its metrics: {"metrics": {NAME: value, ...}, ...} instead of the
//      positional array "m" (TrialOutcomeToJson), so a build that adds a metric reuses stored
//      trials (the new metric is absent for them) instead of running them again. Rows in the
//      old form with the 13 metrics of versions 1-2 are rewritten by name, numbers kept as
//      their exact text; other rows are left as they are (unreadable: their trials run again).
//   4  jobs.executor ('local' or 'slurm': what runs the job) and slurm_arrays (one row per
//      sbatch of a job's shard script: the Slurm array id, the task indices it ran, the shard
//      count and work directory), so a restarted service keeps following its arrays.
#include <string>

#include "serve/sqlite_db.h"

namespace mcb::serve {

inline constexpr int kSchemaVersion = 4;

// PRAGMA user_version: 0 for a new, empty database.
int SchemaVersion(const Db& db);

// Applies migrations up to `target` (1..kSchemaVersion). False with *error set when a
// migration fails (the database then stays at the last whole version) or when the database is
// newer than `target`.
bool MigrateSchema(const Db& db, int target, std::string* error);

// True when the database's tables, indexes and columns are exactly those the migrations give
// at its user_version (0: no tables at all). A dropped table, a foreign database that happens
// to carry a user_version, or unreadable schema pages give false with *error naming what
// differs. A version newer than kSchemaVersion is left to MigrateSchema to refuse.
bool CheckSchema(const Db& db, std::string* error);

// PRAGMA quick_check: false with *error holding SQLite's first findings when a page is damaged.
bool CheckIntegrity(const Db& db, std::string* error);

}  // namespace mcb::serve
