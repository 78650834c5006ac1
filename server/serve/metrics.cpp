// Prometheus text format: https://prometheus.io/docs/instrumenting/exposition_formats/
#include "serve/metrics.h"

#include <algorithm>
#include <sstream>

namespace mcb::serve {
namespace {

constexpr std::int64_t kRateWindowS = 10;

std::string Escape(const std::string& v) {
  std::string out;
  for (char c : v) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out;
}

}  // namespace

void Metrics::ObserveRequest(const std::string& method, const std::string& route, int status,
                             double seconds) {
  std::lock_guard lock(mutex_);
  ++requests_[{method, route, status}];
  Histogram& h = latency_[{method, route}];
  ++h.count;
  h.sum += seconds;
  for (std::size_t i = 0; i < kBuckets.size(); ++i)
    if (seconds <= kBuckets[i]) ++h.counts[i];
}

void Metrics::AddTrials(std::uint64_t n) {
  const std::int64_t second =
      std::chrono::duration_cast<std::chrono::seconds>(Clock::now() - start_).count();
  std::lock_guard lock(mutex_);
  trials_total_ += n;
  if (trials_by_second_.empty() || trials_by_second_.back().first != second)
    trials_by_second_.emplace_back(second, 0);
  trials_by_second_.back().second += n;
  while (trials_by_second_.size() > static_cast<std::size_t>(kRateWindowS) + 1)
    trials_by_second_.pop_front();
}

double Metrics::TrialsPerSecondLocked(Clock::time_point now) {
  const std::int64_t second = std::chrono::duration_cast<std::chrono::seconds>(now - start_).count();
  std::uint64_t n = 0;
  for (const auto& [s, count] : trials_by_second_)
    if (s > second - kRateWindowS) n += count;
  const double window = static_cast<double>(std::min<std::int64_t>(kRateWindowS, second + 1));
  return static_cast<double>(n) / window;
}

double Metrics::TrialsPerSecond() {
  std::lock_guard lock(mutex_);
  return TrialsPerSecondLocked(Clock::now());
}

void Metrics::AddSection(std::function<std::string()> render) {
  sections_.push_back(std::move(render));
}

std::string Metrics::Render(const std::map<JobStatus, std::int64_t>& jobs_by_status,
                            std::size_t queue_length, std::size_t running) {
  std::lock_guard lock(mutex_);
  std::ostringstream out;
  out << "# HELP mcbench_jobs Jobs in the store by status.\n# TYPE mcbench_jobs gauge\n";
  for (const auto& [status, n] : jobs_by_status)
    out << "mcbench_jobs{status=\"" << StatusName(status) << "\"} " << n << "\n";
  out << "# HELP mcbench_queue_length Jobs waiting for a worker.\n"
         "# TYPE mcbench_queue_length gauge\nmcbench_queue_length "
      << queue_length << "\n";
  out << "# HELP mcbench_jobs_running Jobs being run now.\n# TYPE mcbench_jobs_running gauge\n"
         "mcbench_jobs_running "
      << running << "\n";
  out << "# HELP mcbench_trials_completed_total Trials finished by this process.\n"
         "# TYPE mcbench_trials_completed_total counter\nmcbench_trials_completed_total "
      << trials_total_ << "\n";
  out << "# HELP mcbench_trials_per_second Trials finished per second over the last 10 s.\n"
         "# TYPE mcbench_trials_per_second gauge\nmcbench_trials_per_second "
      << TrialsPerSecondLocked(Clock::now()) << "\n";
  out << "# HELP mcbench_store_write_failures_total Store writes the database refused (retried).\n"
         "# TYPE mcbench_store_write_failures_total counter\nmcbench_store_write_failures_total "
      << store_write_failures_.load() << "\n";
  out << "# HELP mcbench_store_writes_retrying Job transitions waiting to be retried.\n"
         "# TYPE mcbench_store_writes_retrying gauge\nmcbench_store_writes_retrying "
      << store_writes_retrying_.load() << "\n";
  out << "# HELP mcbench_http_requests_total HTTP requests by method, route and status.\n"
         "# TYPE mcbench_http_requests_total counter\n";
  for (const auto& [key, n] : requests_) {
    const auto& [method, route, status] = key;
    out << "mcbench_http_requests_total{method=\"" << Escape(method) << "\",route=\""
        << Escape(route) << "\",status=\"" << status << "\"} " << n << "\n";
  }
  out << "# HELP mcbench_http_request_duration_seconds HTTP request latency.\n"
         "# TYPE mcbench_http_request_duration_seconds histogram\n";
  for (const auto& [key, h] : latency_) {
    const std::string labels =
        "method=\"" + Escape(key.first) + "\",route=\"" + Escape(key.second) + "\"";
    for (std::size_t i = 0; i < kBuckets.size(); ++i)
      out << "mcbench_http_request_duration_seconds_bucket{" << labels << ",le=\"" << kBuckets[i]
          << "\"} " << h.counts[i] << "\n";
    out << "mcbench_http_request_duration_seconds_bucket{" << labels << ",le=\"+Inf\"} "
        << h.count << "\n";
    out << "mcbench_http_request_duration_seconds_sum{" << labels << "} " << h.sum << "\n";
    out << "mcbench_http_request_duration_seconds_count{" << labels << "} " << h.count << "\n";
  }
  for (const auto& section : sections_) out << section();
  return out.str();
}

}  // namespace mcb::serve
