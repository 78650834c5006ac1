#include "serve/store_retry.h"

#include <algorithm>
#include <thread>

namespace mcb::serve {

bool RetryStoreWrite(JobStore& store, EventLog& log, Metrics& metrics, const std::string& job_id,
                     const std::string& what, const std::function<bool(std::string*)>& write,
                     const std::function<bool()>& give_up,
                     const std::function<void(const std::string&)>& on_error,
                     StoreRetryPolicy policy) {
  std::chrono::milliseconds delay = policy.first_delay;
  int attempt = 1;
  std::string error;
  while (!write(&error)) {
    metrics.StoreWriteFailed();
    if (attempt == 1) metrics.StoreRetrying(+1);
    const std::string shown = "the store refused " + what + ": " + error + "; retrying (attempt " +
                              std::to_string(attempt) + ")";
    log.Write("store_error", {{"id", job_id}, {"write", what}, {"message", error},
                              {"attempt", attempt}, {"retry_in_ms", delay.count()}});
    on_error(shown);
    const auto until = std::chrono::steady_clock::now() + delay;
    while (std::chrono::steady_clock::now() < until) {
      if (give_up()) {
        metrics.StoreRetrying(-1);
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::string ignored;
    store.Checkpoint(&ignored);  // frees the WAL's space when the disk has room again
    delay = std::min(delay * 2, policy.max_delay);
    ++attempt;
    error.clear();
  }
  if (attempt > 1) {
    metrics.StoreRetrying(-1);
    log.Write("store_recovered", {{"id", job_id}, {"write", what}, {"attempts", attempt}});
    on_error("");
  }
  return true;
}

}  // namespace mcb::serve
