// FNV-1a: http://www.isthe.com/chongo/tech/comp/fnv/ (offset basis and prime of the 64-bit form).
#include "slurm/shard_set.h"

#include <cstdio>
#include <map>

namespace mcb::slurm {

std::string SpecHash(const std::string& spec_json) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : spec_json) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::optional<std::string> CheckShardSet(const std::vector<JobResult>& shards,
                                         const std::vector<std::string>& names) {
  if (shards.empty()) return "no shard results given";
  auto name = [&](std::size_t i) { return i < names.size() ? names[i] : "part " + std::to_string(i + 1); };
  const std::string hash = SpecHash(shards[0].spec_json);
  for (std::size_t i = 1; i < shards.size(); ++i) {
    if (shards[i].spec_json != shards[0].spec_json)
      return name(i) + " is a shard of a different job (spec hash " + SpecHash(shards[i].spec_json) +
             ") than " + name(0) + " (spec hash " + hash + ")";
  }
  const std::uint64_t n = shards[0].shard_count;
  for (std::size_t i = 1; i < shards.size(); ++i) {
    if (shards[i].shard_count != n)
      return name(i) + " is shard " + std::to_string(shards[i].shard_index) + " of " +
             std::to_string(shards[i].shard_count) + " but " + name(0) + " is shard " +
             std::to_string(shards[0].shard_index) + " of " + std::to_string(n) +
             ": the parts were split differently";
  }
  std::map<std::uint64_t, std::vector<std::string>> by_index;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    if (shards[i].shard_index >= n)
      return name(i) + " has shard index " + std::to_string(shards[i].shard_index) +
             ", outside 0.." + std::to_string(n - 1);
    by_index[shards[i].shard_index].push_back(name(i));
  }
  std::string missing, twice;
  std::size_t n_missing = 0;
  for (std::uint64_t k = 0; k < n; ++k) {
    auto it = by_index.find(k);
    if (it == by_index.end()) {
      missing += (missing.empty() ? "" : ", ") + std::to_string(k);
      ++n_missing;
    } else if (it->second.size() > 1) {
      std::string files;
      for (const auto& f : it->second) files += (files.empty() ? "" : ", ") + f;
      twice += std::string(twice.empty() ? "" : "; ") + "shard " + std::to_string(k) +
               " is given " + std::to_string(it->second.size()) + " times (" + files + ")";
    }
  }
  std::string message;
  if (n_missing > 0)
    message = std::string(n_missing == 1 ? "shard " : "shards ") + missing + " of " + std::to_string(n) +
              (n_missing == 1 ? " is" : " are") + " missing";
  if (!twice.empty()) message += (message.empty() ? "" : "; ") + twice;
  if (message.empty()) return std::nullopt;
  return message + " (spec hash " + hash + ")";
}

}  // namespace mcb::slurm
