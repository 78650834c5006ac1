#pragma once
// What the slurm executor keeps in the job store (schema version 4, store_schema.h): the
// executor of a job, its progress, and every array it submitted for it, so that a restarted
// service finds the arrays again instead of submitting the job twice. A second connection to
// the same SQLite file (WAL; the JobStore's schema must already be migrated). Thread-safe.
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "serve/sqlite_db.h"
#include "slurm/shard_tracker.h"

namespace mcb::serve {

struct StoredArray {
  slurm::ArraySubmission submission;
  int shard_count = 0;
  std::string work_dir;
};

class SlurmStore {
 public:
  static std::unique_ptr<SlurmStore> Open(const std::string& db_path, std::string* error);
  bool SetExecutor(const std::string& job_id, const std::string& executor);
  bool SetTrialsDone(const std::string& job_id, std::int64_t trials_done);
  bool AddArray(const std::string& job_id, const StoredArray& array, std::int64_t now_ms,
                std::string* error);
  // In submission order.
  std::vector<StoredArray> Arrays(const std::string& job_id);

 private:
  explicit SlurmStore(Db db) : db_(std::move(db)) {}
  std::mutex mutex_;
  Db db_;
};

}  // namespace mcb::serve
