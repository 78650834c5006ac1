#include "mcb/runner/result_json.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

namespace mcb {
namespace {

using nlohmann::json;
using ordered = nlohmann::ordered_json;

ordered Number(double v) { return std::isfinite(v) ? ordered(v) : ordered(nullptr); }

ordered SummaryJson(const Summary& s) {
  ordered j;
  j["n"] = s.n;
  j["mean"] = Number(s.mean);
  j["std"] = Number(s.std);
  j["stderr"] = Number(s.stderr_);
  j["ci95"] = ordered::array({Number(s.ci95_lo), Number(s.ci95_hi)});
  j["min"] = Number(s.min);
  j["p05"] = Number(s.p05);
  j["p50"] = Number(s.p50);
  j["p95"] = Number(s.p95);
  j["max"] = Number(s.max);
  return j;
}

std::vector<double> Values(const PointResult& p, Metric m) {
  std::vector<double> v;
  v.reserve(p.outcomes.size());
  for (const auto& o : p.outcomes) v.push_back(o.Get(m));
  return v;
}

ordered ParamsJson(const PointResult& p) {
  ordered j = ordered::object();
  for (const auto& [path, value] : p.params) j[path] = ordered::parse(value);
  return j;
}

}  // namespace

std::string ResultToJson(const JobResult& r) {
  ordered doc;
  doc["version"] = 1;
  doc["name"] = r.name;
  doc["seed"] = r.seed;
  doc["trials"] = r.trials;
  doc["sweep"] = r.sweep_method.empty() ? ordered(nullptr) : ordered{{"method", r.sweep_method}};
  if (r.shard_count > 1) doc["shard"] = {{"index", r.shard_index}, {"count", r.shard_count}};
  doc["spec"] = ordered::parse(r.spec_json);
  ordered points = ordered::array();
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const PointResult& p = r.points[i];
    ordered pj;
    pj["index"] = i;
    pj["params"] = ParamsJson(p);
    pj["trials"] = p.outcomes.size();
    ordered metrics = ordered::object();
    ordered per_trial = ordered::object();
    per_trial["trial"] = p.trial_indices;
    for (Metric m : r.metrics) {
      const auto values = Values(p, m);
      const Summary s = Summarize(values);
      if (s.n == 0) continue;
      metrics[std::string(MetricName(m))] = SummaryJson(s);
      ordered arr = ordered::array();
      for (double v : values) arr.push_back(Number(v));
      per_trial[std::string(MetricName(m))] = std::move(arr);
    }
    std::uint64_t lost = 0, diverged = 0, errors = 0;
    ordered error_messages = ordered::array();
    for (std::size_t k = 0; k < p.outcomes.size(); ++k) {
      const auto& o = p.outcomes[k];
      lost += o.lost;
      diverged += o.diverged;
      if (o.error) {
        ++errors;
        if (error_messages.size() < 10)
          error_messages.push_back({{"trial", p.trial_indices[k]}, {"message", o.error_message}});
      }
    }
    pj["metrics"] = std::move(metrics);
    pj["failures"] = {{"lost", lost}, {"diverged", diverged}, {"errors", errors}};
    if (!error_messages.empty()) pj["errors"] = std::move(error_messages);
    pj["per_trial"] = std::move(per_trial);
    const PointTiming& t = p.timing;
    pj["timing"] = {{"wall_s", t.wall_s},
                    {"trial_wall_s", SummaryJson(t.trial_wall_s)},
                    {"step_ns", {{"p50", t.step_ns_p50}, {"p99", t.step_ns_p99}}},
                    {"particle_steps_per_s", t.particle_steps_per_s},
                    {"trials_per_s", t.trials_per_s}};
    points.push_back(std::move(pj));
  }
  doc["points"] = std::move(points);
  doc["cancelled"] = r.cancelled;
  doc["engine"] = {{"version", r.engine.version},     {"git_revision", r.engine.git_revision},
                   {"build_type", r.engine.build_type}, {"compiler", r.engine.compiler},
                   {"cpu", r.engine.cpu},              {"threads", r.engine.threads}};
  doc["timing"] = {{"wall_s", r.wall_s}, {"peak_rss_bytes", r.peak_rss_bytes}};
  return doc.dump(2) + "\n";
}

std::string TrialsToCsv(const JobResult& r) {
  std::ostringstream out;
  out << "point,trial";
  std::vector<std::string> param_names;
  if (!r.points.empty())
    for (const auto& [path, value] : r.points.front().params) param_names.push_back(path);
  for (const auto& n : param_names) out << ',' << n;
  for (Metric m : r.metrics) out << ',' << MetricName(m);
  out << ",lost,diverged,error,wall_s\n";
  char buf[64];
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const PointResult& p = r.points[i];
    for (std::size_t k = 0; k < p.outcomes.size(); ++k) {
      const auto& o = p.outcomes[k];
      out << i << ',' << p.trial_indices[k];
      for (const auto& [path, value] : p.params) {
        std::string v = value;
        if (!v.empty() && v.front() == '"') v = v.substr(1, v.size() - 2);
        out << ',' << v;
      }
      for (Metric m : r.metrics) {
        const double v = o.Get(m);
        if (std::isfinite(v)) {
          std::snprintf(buf, sizeof buf, "%.17g", v);
          out << ',' << buf;
        } else {
          out << ',';
        }
      }
      std::snprintf(buf, sizeof buf, "%.6g", o.wall_s);
      out << ',' << o.lost << ',' << o.diverged << ',' << o.error << ',' << buf << '\n';
    }
  }
  return out.str();
}

std::string SummaryTable(const JobResult& r) {
  std::ostringstream out;
  char buf[256];
  const Metric shown[] = {Metric::kPositionRmse, Metric::kPositionP95, Metric::kHeadingRmse,
                          Metric::kNeesIn95, Metric::kLost};
  std::snprintf(buf, sizeof buf, "%-5s %-34s %7s", "point", "params", "trials");
  out << buf;
  for (Metric m : shown) {
    std::snprintf(buf, sizeof buf, " %24s", std::string(MetricName(m)).c_str());
    out << buf;
  }
  out << "   trials/s\n";
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const PointResult& p = r.points[i];
    std::string params;
    for (const auto& [path, value] : p.params) params += (params.empty() ? "" : " ") + path + "=" + value;
    if (params.empty()) params = "-";
    if (params.size() > 34) params = params.substr(0, 31) + "...";
    std::snprintf(buf, sizeof buf, "%-5zu %-34s %7zu", i, params.c_str(), p.outcomes.size());
    out << buf;
    for (Metric m : shown) {
      const Summary s = Summarize(Values(p, m));
      if (s.n == 0) {
        std::snprintf(buf, sizeof buf, " %24s", "-");
      } else if (s.n == 1 || !std::isfinite(s.ci95_hi)) {
        std::snprintf(buf, sizeof buf, " %24.4g", s.mean);
      } else {
        std::snprintf(buf, sizeof buf, " %11.4g +- %-9.2g", s.mean, s.ci95_hi - s.mean);
      }
      out << buf;
    }
    std::snprintf(buf, sizeof buf, "   %8.3g\n", p.timing.trials_per_s);
    out << buf;
  }
  if (!r.points.empty()) {
    std::uint64_t lost = 0, errors = 0, trials = 0;
    for (const auto& p : r.points)
      for (const auto& o : p.outcomes) {
        lost += o.lost;
        errors += o.error;
        ++trials;
      }
    std::snprintf(buf, sizeof buf, "%llu trials in %.3g s on %d threads; lost %llu, errors %llu%s\n",
                  static_cast<unsigned long long>(trials), r.wall_s, r.engine.threads,
                  static_cast<unsigned long long>(lost), static_cast<unsigned long long>(errors),
                  r.cancelled ? " (cancelled)" : "");
    out << buf;
  }
  return out.str();
}

}  // namespace mcb
