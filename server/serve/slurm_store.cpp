#include "serve/slurm_store.h"

namespace mcb::serve {

std::unique_ptr<SlurmStore> SlurmStore::Open(const std::string& db_path, std::string* error) {
  auto db = Db::Open(db_path, error);
  if (!db) return nullptr;
  return std::unique_ptr<SlurmStore>(new SlurmStore(std::move(*db)));
}

bool SlurmStore::SetExecutor(const std::string& job_id, const std::string& executor) {
  std::lock_guard lock(mutex_);
  Statement st = db_.Prepare("UPDATE jobs SET executor = ? WHERE id = ?");
  st.Bind(1, std::string_view(executor)).Bind(2, std::string_view(job_id));
  return st.Run();
}

bool SlurmStore::SetTrialsDone(const std::string& job_id, std::int64_t trials_done) {
  std::lock_guard lock(mutex_);
  Statement st = db_.Prepare("UPDATE jobs SET trials_done = ? WHERE id = ?");
  st.Bind(1, trials_done).Bind(2, std::string_view(job_id));
  return st.Run();
}

bool SlurmStore::AddArray(const std::string& job_id, const StoredArray& a, std::int64_t now_ms,
                          std::string* error) {
  std::lock_guard lock(mutex_);
  Statement st = db_.Prepare(
      "INSERT OR REPLACE INTO slurm_arrays (job_id, array_id, shard_count, indices, work_dir, "
      "submitted_ms) VALUES (?, ?, ?, ?, ?, ?)");
  st.Bind(1, std::string_view(job_id)).Bind(2, std::string_view(a.submission.array_id));
  st.Bind(3, std::int64_t{a.shard_count});
  const std::string indices = slurm::FormatIndexList(a.submission.indices);
  st.Bind(4, std::string_view(indices)).Bind(5, std::string_view(a.work_dir)).Bind(6, now_ms);
  if (!st.Run()) {
    *error = "cannot record Slurm array " + a.submission.array_id + ": " + st.error();
    return false;
  }
  return true;
}

std::vector<StoredArray> SlurmStore::Arrays(const std::string& job_id) {
  std::lock_guard lock(mutex_);
  Statement st = db_.Prepare(
      "SELECT array_id, shard_count, indices, work_dir FROM slurm_arrays WHERE job_id = ? "
      "ORDER BY submitted_ms, CAST(array_id AS INTEGER)");
  std::vector<StoredArray> out;
  st.Bind(1, std::string_view(job_id));
  while (st.Step()) {
    StoredArray a;
    a.submission.array_id = st.Text(0);
    a.shard_count = static_cast<int>(st.Int(1));
    a.submission.indices = slurm::ParseIndexList(st.Text(2)).value_or(std::vector<int>{});
    a.work_dir = st.Text(3);
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace mcb::serve
