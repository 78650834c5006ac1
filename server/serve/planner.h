#pragma once
// Plans job specs for the service (PlanJob with the service's limits) through one long-lived
// DataCache, so that parsed logs and fitted models are built once, not per request. The cache
// is replaced every `plans_per_cache` plans so that specs naming many different inputs cannot
// grow it without bound. Its on-disk part (core/disk_cache.h) is the environment's directory,
// shared with CLI runs. Thread-safe.
#include <memory>
#include <mutex>
#include <string_view>

#include "mcb/core/data_cache.h"
#include "mcb/core/data_root.h"
#include "mcb/runner/job_spec.h"
#include "mcb/runner/scenario_catalog.h"

namespace mcb::serve {

class Planner {
 public:
  // `filters` (built-ins plus loaded plugins) must outlive the planner; null: built-ins only.
  Planner(const DataRoot& data, const ScenarioCatalog& catalog, JobLimits limits,
          const FilterRegistry* filters = nullptr, int plans_per_cache = 500)
      : data_(data), catalog_(catalog), limits_(limits), filters_(filters),
        plans_per_cache_(plans_per_cache) {}

  Expected<JobPlan> Plan(std::string_view spec_text);

 private:
  const DataRoot& data_;
  const ScenarioCatalog& catalog_;
  const JobLimits limits_;
  const FilterRegistry* const filters_;
  const int plans_per_cache_;
  std::mutex mutex_;
  std::shared_ptr<DataCache> cache_ = std::make_shared<DataCache>(DiskCache::Find());
  int plans_ = 0;
};

}  // namespace mcb::serve
