#include "slurm/shard_tracker.h"

#include <algorithm>
#include <map>
#include <system_error>

namespace mcb::slurm {

void ShardTracker::Add(const ArraySubmission& submission) {
  submissions_.push_back(submission);
  for (int k : submission.indices) {
    if (k < 0 || k >= layout_.shard_count()) continue;
    ShardStatus& s = shards_[static_cast<std::size_t>(k)];
    s.index = k;
    s.slurm_id = submission.array_id + "_" + std::to_string(k);
    s.state = TaskState::kPending;
    s.gone_polls = 0;
    ++s.attempts;
  }
}

std::optional<ArraySubmission> ShardTracker::SubmitAll(std::string* error) {
  std::vector<int> all;
  for (int k = 0; k < layout_.shard_count(); ++k) all.push_back(k);
  auto id = client_.Submit({layout_.shard_script().string(), all, ""}, error);
  if (!id) return std::nullopt;
  ArraySubmission s{*id, all};
  Add(s);
  return s;
}

std::optional<ArraySubmission> ShardTracker::Resubmit(int index, std::string* error) {
  auto id = client_.Submit({layout_.shard_script().string(), std::vector<int>{index}, ""}, error);
  if (!id) return std::nullopt;
  ArraySubmission s{*id, {index}};
  Add(s);
  return s;
}

const std::vector<ShardStatus>& ShardTracker::Poll() {
  for (std::size_t k = 0; k < shards_.size(); ++k) shards_[k].index = static_cast<int>(k);
  std::map<std::string, std::map<int, TaskState>> by_array;
  for (const ArraySubmission& sub : submissions_) {
    const bool needed = std::any_of(sub.indices.begin(), sub.indices.end(), [&](int k) {
      return k >= 0 && k < layout_.shard_count() &&
             shards_[static_cast<std::size_t>(k)].slurm_id == sub.array_id + "_" + std::to_string(k) &&
             !shards_[static_cast<std::size_t>(k)].done;
    });
    if (needed && !by_array.count(sub.array_id)) by_array[sub.array_id] = client_.Tasks(sub.array_id);
  }
  for (ShardStatus& s : shards_) {
    if (s.done || s.slurm_id.empty()) continue;
    const std::string array_id = s.slurm_id.substr(0, s.slurm_id.find('_'));
    const auto& tasks = by_array[array_id];
    const auto it = tasks.find(s.index);
    s.state = it == tasks.end() ? TaskState::kGone : it->second;
    s.gone_polls = s.state == TaskState::kGone ? s.gone_polls + 1 : 0;
  }
  for (ShardStatus& s : shards_) {
    std::error_code ec;
    if (!s.done && std::filesystem::exists(layout_.shard_result(s.index), ec)) {
      s.done = true;
      s.state = TaskState::kCompleted;
    }
  }
  return shards_;
}

bool ShardTracker::AllDone() const {
  return std::all_of(shards_.begin(), shards_.end(), [](const ShardStatus& s) { return s.done; });
}

std::vector<std::string> ShardTracker::ActiveArrays() const {
  std::vector<std::string> out;
  for (const ShardStatus& s : shards_) {
    if (s.slurm_id.empty() || !IsActive(s.state)) continue;
    const std::string id = s.slurm_id.substr(0, s.slurm_id.find('_'));
    if (std::find(out.begin(), out.end(), id) == out.end()) out.push_back(id);
  }
  return out;
}

std::vector<std::string> ShardTracker::AllArrays() const {
  std::vector<std::string> out;
  for (const ArraySubmission& s : submissions_) out.push_back(s.array_id);
  return out;
}

}  // namespace mcb::slurm
