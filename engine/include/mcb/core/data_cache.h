#pragma once
// Memoises expensive, immutable products of input files within one job (parsed logs, fitted
// models), so that 100 sweep points over the same run read and fit it once. Keys name the
// inputs and options completely ("rail-models|calibration.csv|training1.csv|irls"). Errors are
// not cached. Thread-safe; values are shared as const. It also carries the on-disk cache
// (core/disk_cache.h; off unless given) for the few products worth keeping across processes.
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "mcb/core/disk_cache.h"
#include "mcb/core/input_error.h"

namespace mcb {

class DataCache {
 public:
  DataCache() = default;
  explicit DataCache(DiskCache disk) : disk_(std::move(disk)) {}

  const DiskCache& disk() const { return disk_; }

  // build: () -> Expected<std::shared_ptr<const T>>. Called at most once per key on success.
  template <class T, class Build>
  Expected<std::shared_ptr<const T>> GetOrBuild(const std::string& key, Build&& build) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      auto it = entries_.find(key);
      if (it != entries_.end()) return std::static_pointer_cast<const T>(it->second);
    }
    Expected<std::shared_ptr<const T>> built = std::forward<Build>(build)();
    if (!built.ok()) return built;
    std::lock_guard<std::mutex> lock(mu_);
    auto [it, inserted] = entries_.emplace(key, built.value());
    return std::static_pointer_cast<const T>(it->second);
  }

 private:
  const DiskCache disk_{};  // {}: a const member needs an initializer for clang (no user-provided DiskCache())
  std::mutex mu_;
  std::map<std::string, std::shared_ptr<const void>> entries_;
};

}  // namespace mcb
