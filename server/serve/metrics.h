#pragma once
// Service metrics in the Prometheus text exposition format (version 0.0.4):
//   mcbench_jobs{status="queued"|...}            gauge, jobs in the store by status
//   mcbench_queue_length                          gauge, jobs waiting for a worker
//   mcbench_jobs_running                          gauge
//   mcbench_trials_completed_total                counter, trials finished by this process
//   mcbench_trials_per_second                     gauge, over the last 10 s
//   mcbench_store_write_failures_total            counter, store writes the database refused
//   mcbench_store_writes_retrying                 gauge, job transitions waiting for a retry
//   mcbench_http_requests_total{method,route,status}            counter
//   mcbench_http_request_duration_seconds{method,route}         histogram
// Routes are patterns ("/v1/jobs/{id}"), never raw paths, so label sets stay bounded.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "serve/job_store.h"

namespace mcb::serve {

class Metrics {
 public:
  void ObserveRequest(const std::string& method, const std::string& route, int status,
                      double seconds);
  void AddTrials(std::uint64_t n);  // thread-safe, cheap (called per trial)
  double TrialsPerSecond();
  // Store writes refused by the database (store_retry.h) and writes waiting to be retried.
  void StoreWriteFailed() { ++store_write_failures_; }
  void StoreRetrying(int delta) { store_writes_retrying_ += delta; }

  std::string Render(const std::map<JobStatus, std::int64_t>& jobs_by_status,
                     std::size_t queue_length, std::size_t running);
  // More metrics from another part (the HTTP front's connections, the store's faults):
  // `render` returns complete exposition lines, appended to Render()'s text. Add them before
  // the service serves (the list is not locked against Render()).
  void AddSection(std::function<std::string()> render);

 private:
  using Clock = std::chrono::steady_clock;
  static constexpr std::array<double, 10> kBuckets = {0.001, 0.005, 0.01, 0.025, 0.05,
                                                      0.1,   0.25,  0.5,  1.0,   5.0};
  struct Histogram {
    std::array<std::uint64_t, kBuckets.size()> counts{};  // observations <= each bound
    std::uint64_t count = 0;
    double sum = 0.0;
  };
  double TrialsPerSecondLocked(Clock::time_point now);

  std::mutex mutex_;
  std::vector<std::function<std::string()>> sections_;
  std::map<std::tuple<std::string, std::string, int>, std::uint64_t> requests_;
  std::map<std::pair<std::string, std::string>, Histogram> latency_;
  std::uint64_t trials_total_ = 0;
  std::atomic<std::uint64_t> store_write_failures_{0};
  std::atomic<std::int64_t> store_writes_retrying_{0};
  std::deque<std::pair<std::int64_t, std::uint64_t>> trials_by_second_;  // (second, count)
  const Clock::time_point start_ = Clock::now();
};

}  // namespace mcb::serve
