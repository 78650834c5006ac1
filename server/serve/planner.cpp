#include "serve/planner.h"

namespace mcb::serve {

Expected<JobPlan> Planner::Plan(std::string_view spec_text) {
  std::shared_ptr<DataCache> cache;
  {
    std::lock_guard lock(mutex_);
    if (++plans_ > plans_per_cache_) {
      cache_ = std::make_shared<DataCache>(DiskCache::Find());  // plans made earlier keep what they share
      plans_ = 1;
    }
    cache = cache_;
  }
  return PlanJob(spec_text, data_, catalog_, limits_, *cache, filters_);
}

}  // namespace mcb::serve
