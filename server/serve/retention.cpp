#include "serve/retention.h"

namespace mcb::serve {

Retention::Retention(JobStore& store, EventLog& log, RetentionPolicy policy)
    : store_(store), log_(log), policy_(policy), thread_([this] { Loop(); }) {}

Retention::~Retention() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

std::int64_t Retention::RunOnce() {
  if (policy_.retain_days <= 0 && policy_.max_jobs <= 0) return 0;
  const std::int64_t before =
      policy_.retain_days > 0 ? NowMs() - policy_.retain_days * 86'400'000 : 0;
  std::string error;
  const std::int64_t purged = store_.PurgeFinished(before, policy_.max_jobs, &error);
  if (purged < 0) {
    log_.Write("store_error", {{"write", "purge"}, {"message", error}});
    return -1;
  }
  if (purged == 0) return 0;
  const std::int64_t pages = store_.ReclaimSpace(&error);
  log_.Write("purged", {{"jobs", purged}, {"pages_released", pages},
                        {"retain_days", policy_.retain_days}, {"max_jobs", policy_.max_jobs}});
  return purged;
}

void Retention::Loop() {
  std::unique_lock lock(mutex_);
  while (!stop_) {
    lock.unlock();
    RunOnce();
    lock.lock();
    wake_.wait_for(lock, policy_.interval, [&] { return stop_; });
  }
}

}  // namespace mcb::serve
