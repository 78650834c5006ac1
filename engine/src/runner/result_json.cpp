#include "mcb/runner/result_json.h"


#include "mcb/runner/comparison.h"
#include "mcb/runner/job_spec.h"
#include "mcb/stats/metric_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <limits>
#include <sstream>
#include <string_view>

namespace mcb {
namespace {

using nlohmann::json;
using ordered = nlohmann::ordered_json;

ordered Number(double v) { return std::isfinite(v) ? ordered(v) : ordered(nullptr); }

// One CSV field (RFC 4180): quoted, with its quotes doubled, when it holds a comma, a quote or
// a line break (a sweep point's whole filter object is JSON with all three possible).
std::string CsvField(std::string_view v) {
  if (v.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(v);
  std::string q = "\"";
  for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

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

// The consistency block of a point (stats/consistency.h); the per-step sums are what merging
// needs, the rest is derived from them and the per-trial metrics.
ordered ConsistencyJson(const JobResult& r, const PointResult& p) {
  auto has = [&](Metric m) { return std::find(r.metrics.begin(), r.metrics.end(), m) != r.metrics.end(); };
  const PointConsistency c = TestPoint(p.outcomes, p.step_nees);
  ordered out = ordered::object();
  auto test = [](const ChiSquareMeanTest& t, const char* value_name, const char* samples_name) {
    return ordered{{value_name, Number(t.mean_per_dof)},
                   {samples_name, t.samples},
                   {"chi2_dof", t.dof},
                   {"interval95", {Number(t.interval.lo), Number(t.interval.hi)}},
                   {"verdict", VerdictName(t.verdict)}};
  };
  if (has(Metric::kNeesMean) && has(Metric::kNeesDof) && c.nees.verdict != Verdict::kNone)
    out["nees"] = test(c.nees, "anees", "trials");
  if (has(Metric::kNeesRefMean) && has(Metric::kNeesDof) && c.nees_reference.verdict != Verdict::kNone)
    out["nees_reference"] = test(c.nees_reference, "anees", "trials");
  if (has(Metric::kNisMean) && has(Metric::kNisDof) && c.nis.verdict != Verdict::kNone)
    out["nis"] = test(c.nis, "anis", "dof");
  if (has(Metric::kNisAutocorr) && has(Metric::kNisPairs) && c.whiteness.trials > 0) {
    out["nis_whiteness"] = {{"autocorr", Number(c.whiteness.autocorr)},
                            {"bound95", Number(c.whiteness.bound95)},
                            {"trials", c.whiteness.trials},
                            {"verdict", c.whiteness.white ? "white" : "correlated"}};
  }
  if (!p.step_nees.empty() && p.step_nees.dof > 0) {
    ordered step = ordered::array(), trials = ordered::array(), sums = ordered::array(), anees = ordered::array();
    for (const auto& [k, cell] : p.step_nees.steps) {
      step.push_back(k);
      trials.push_back(cell.trials);
      sums.push_back(cell.sum_micro);
      anees.push_back(cell.trials == 0 ? ordered(nullptr)
                                       : Number(static_cast<double>(cell.sum_micro) * 1e-6 /
                                                static_cast<double>(cell.trials)));
    }
    out["nees_per_step"] = {{"dof", p.step_nees.dof},     {"steps", c.steps.steps},
                            {"inside95", Number(c.steps.fraction)},
                            {"step", std::move(step)},   {"trials", std::move(trials)},
                            {"anees", std::move(anees)}, {"sum_micro", std::move(sums)}};
  }
  return out;
}

// Reads `consistency.nees_per_step` back into sums; returns an error text or "".
std::string ReadStepNees(const json& c, const std::string& where, StepNeesSums* sums) {
  if (!c.contains("nees_per_step")) return "";
  const json& s = c["nees_per_step"];
  if (!s.is_object() || !s.contains("step") || !s.contains("trials") || !s.contains("sum_micro"))
    return "expected {dof, step, trials, sum_micro}";
  const json &step = s["step"], &trials = s["trials"], &sum = s["sum_micro"];
  if (!step.is_array() || !trials.is_array() || !sum.is_array() || step.size() != trials.size() ||
      step.size() != sum.size())
    return "step, trials and sum_micro must be arrays of one length (" + where + ")";
  sums->dof = s.value("dof", 0);
  for (std::size_t i = 0; i < step.size(); ++i)
    sums->steps[step[i].get<std::uint64_t>()] = StepNeesCell{sum[i].get<std::int64_t>(), trials[i].get<std::uint64_t>()};
  return "";
}

Expected<JobResult> ReadResult(const json& doc, const std::string& name) {
  auto bad = [&](const std::string& where, const std::string& what) {
    return InputError{name + ": " + where, what, "bad_result"};
  };
  if (!doc.is_object() || doc.value("version", 0) != 1)
    return bad("/version", "not an mcbench result (expected \"version\": 1)");
  if (!doc.contains("points") || !doc["points"].is_array()) return bad("/points", "missing points array");
  if (!doc.contains("spec") || !doc["spec"].is_object()) return bad("/spec", "missing spec object");
  JobResult r;
  r.name = doc.value("name", "");
  r.seed = doc.value("seed", std::uint64_t{0});
  r.trials = doc.value("trials", std::int64_t{0});
  if (doc.contains("sweep") && doc["sweep"].is_object()) r.sweep_method = doc["sweep"].value("method", "");
  if (doc.contains("shard") && doc["shard"].is_object()) {
    r.shard_index = doc["shard"].value("index", std::uint64_t{0});
    r.shard_count = doc["shard"].value("count", std::uint64_t{1});
  }
  r.spec_json = doc["spec"].dump();
  if (!r.sweep_method.empty()) {
    auto design = DesignOf(r.spec_json);
    if (!design.ok()) return bad("/spec/sweep", Describe(design.error()));
    r.design = *design;
  }
  r.cancelled = doc.value("cancelled", false);
  if (doc.contains("engine") && doc["engine"].is_object()) {
    const json& e = doc["engine"];
    r.engine = EngineInfo{e.value("version", ""), e.value("git_revision", ""), e.value("build_type", ""),
                          e.value("compiler", ""), e.value("cpu", ""), e.value("threads", 0),
                          e.value("simd", "")};
  }
  std::vector<bool> seen(kMetricCount, false);
  for (std::size_t i = 0; i < doc["points"].size(); ++i) {
    const json& pj = doc["points"][i];
    const std::string where = "/points/" + std::to_string(i);
    if (!pj.is_object() || !pj.contains("per_trial") || !pj["per_trial"].is_object())
      return bad(where + "/per_trial", "missing per-trial values");
    const json& pt = pj["per_trial"];
    if (!pt.contains("trial") || !pt["trial"].is_array()) return bad(where + "/per_trial/trial", "missing");
    PointResult p;
    if (pj.contains("params") && pj["params"].is_object())
      for (const auto& [path, value] : pj["params"].items()) p.params.emplace_back(path, value.dump());
    const std::size_t n = pt["trial"].size();
    p.outcomes.resize(n);
    for (std::size_t k = 0; k < n; ++k) p.trial_indices.push_back(pt["trial"][k].get<std::uint64_t>());
    for (const auto& [key, arr] : pt.items()) {
      if (key == "trial") continue;
      if (!arr.is_array() || arr.size() != n)
        return bad(where + "/per_trial/" + key, "expected an array of " + std::to_string(n) + " values");
      for (std::size_t k = 0; k < n; ++k) {
        const json& v = arr[k];
        TrialOutcome& o = p.outcomes[k];
        if (key == "diverged") o.diverged = v.get<int>() != 0;
        else if (key == "error") {
          o.error = v.is_string();
          if (o.error) o.error_message = v.get<std::string>();
        } else {
          const Metric m = MetricFromName(key);
          if (m == Metric::kCount) return bad(where + "/per_trial/" + key, "unknown metric");
          seen[static_cast<int>(m)] = true;
          o.metrics[static_cast<int>(m)] = v.is_number() ? v.get<double>() : kNaN;
          if (m == Metric::kLost) o.lost = v.is_number() && v.get<double>() != 0.0;
        }
      }
    }
    if (pj.contains("consistency") && pj["consistency"].is_object()) {
      auto steps = ReadStepNees(pj["consistency"], where + "/consistency/nees_per_step", &p.step_nees);
      if (!steps.empty()) return bad(where + "/consistency/nees_per_step", steps);
    }
    if (pj.contains("timing") && pj["timing"].is_object()) {
      p.timing.wall_s = pj["timing"].value("wall_s", 0.0);
      p.timing.trials_per_s = pj["timing"].value("trials_per_s", 0.0);
      p.timing.particle_steps_per_s = pj["timing"].value("particle_steps_per_s", 0.0);
    }
    r.points.push_back(std::move(p));
  }
  for (int m = 0; m < kMetricCount; ++m)
    if (seen[m]) r.metrics.push_back(static_cast<Metric>(m));
  if (doc.contains("timing") && doc["timing"].is_object()) r.wall_s = doc["timing"].value("wall_s", 0.0);
  return r;
}

ordered SensitivityJson(const JobResult& r) {
  const SweepDesign& d = r.design;
  ordered out = {{"method", r.sweep_method}};
  ordered metrics = ordered::object();
  if (r.sweep_method == "oat") {
    out["center_point"] = d.reference;
    for (Metric m : r.metrics) {
      ordered per_param = ordered::object();
      for (const auto& path : d.parameters) per_param[path] = ordered::array();
      for (const auto& op : d.oat) {
        if (op.point >= r.points.size() || d.reference >= r.points.size()) continue;
        const PairedDifference diff = Paired(r.points[op.point], r.points[d.reference], m);
        if (diff.n == 0) continue;
        ordered value = ordered::parse(r.points[op.point].params[op.parameter].second);
        per_param[d.parameters[op.parameter]].push_back(
            {{"point", op.point}, {"value", value}, {"delta", Number(diff.mean)},
             {"ci95", {Number(diff.ci95_lo), Number(diff.ci95_hi)}}, {"n", diff.n}});
      }
      metrics[std::string(MetricName(m))] = std::move(per_param);
    }
  } else {
    out["trajectories"] = d.trajectories;
    out["levels"] = d.levels;
    for (Metric m : r.metrics) {
      ordered per_param = ordered::object();
      for (const MorrisEffect& e : Morris(r, d, m)) {
        if (e.r == 0) continue;
        per_param[d.parameters[e.parameter]] = {
            {"mu", Number(e.mu)}, {"mu_star", Number(e.mu_star)}, {"sigma", Number(e.sigma)},
            {"mu_star_ci95", {Number(e.mu_star_lo), Number(e.mu_star_hi)}}, {"r", e.r}};
      }
      if (!per_param.empty()) metrics[std::string(MetricName(m))] = std::move(per_param);
    }
  }
  out["metrics"] = std::move(metrics);
  return out;
}

}  // namespace

Expected<JobResult> ResultFromJson(std::string_view text, const std::string& display_name) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    // A result cut short (a copy that stopped, a disk that filled) ends inside the document.
    if (e.byte >= text.size())
      return InputError{display_name, "not valid JSON: the text ends after " + std::to_string(text.size()) +
                                          " bytes, inside the document (a truncated file?)", "bad_result"};
    return InputError{display_name, "not valid JSON at byte " + std::to_string(e.byte), "bad_result"};
  } catch (const json::exception&) {  // e.g. a number beyond the range of a double
    return InputError{display_name, "not valid JSON", "bad_result"};
  }
  try {
    return ReadResult(doc, display_name);
  } catch (const json::exception& e) {  // a value of the wrong type deep inside
    return InputError{display_name, std::string("malformed result: ") + e.what(), "bad_result"};
  }
}

Expected<JobResult> MergeShards(std::vector<JobResult> shards) {
  if (shards.empty()) return InputError{"merge", "no shard results given"};
  std::sort(shards.begin(), shards.end(),
            [](const auto& a, const auto& b) { return a.shard_index < b.shard_index; });
  const JobResult& first = shards.front();
  if (shards.size() != first.shard_count) {
    return InputError{"merge", "got " + std::to_string(shards.size()) + " shard results but the job was split into " +
                                   std::to_string(first.shard_count)};
  }
  JobResult merged = first;
  merged.shard_index = 0;
  merged.shard_count = 1;
  for (std::size_t s = 0; s < shards.size(); ++s) {
    const JobResult& r = shards[s];
    if (r.spec_json != first.spec_json) return InputError{"merge", "shard " + std::to_string(r.shard_index) + " ran a different spec"};
    if (r.shard_count != first.shard_count || r.shard_index != s)
      return InputError{"merge", "shard indices must be 0.." + std::to_string(first.shard_count - 1) + ", each once"};
    if (r.points.size() != first.points.size()) return InputError{"merge", "shards have different point counts"};
    if (r.cancelled) merged.cancelled = true;
    merged.wall_s = std::max(merged.wall_s, r.wall_s);
  }
  for (int m = 0; m < kMetricCount; ++m) {  // union of the metrics that had values
    const Metric metric = static_cast<Metric>(m);
    bool any = false;
    for (const auto& r : shards) any = any || std::find(r.metrics.begin(), r.metrics.end(), metric) != r.metrics.end();
    if (any && std::find(merged.metrics.begin(), merged.metrics.end(), metric) == merged.metrics.end())
      merged.metrics.push_back(metric);
  }
  std::sort(merged.metrics.begin(), merged.metrics.end());
  for (std::size_t i = 0; i < merged.points.size(); ++i) {
    std::vector<std::pair<std::uint64_t, const TrialOutcome*>> all;
    for (const auto& r : shards)
      for (std::size_t k = 0; k < r.points[i].outcomes.size(); ++k)
        all.emplace_back(r.points[i].trial_indices[k], &r.points[i].outcomes[k]);
    std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    PointResult& p = merged.points[i];
    p.step_nees = StepNeesSums{};
    for (const auto& r : shards) p.step_nees.Merge(r.points[i].step_nees);
    p.trial_indices.clear();
    std::vector<TrialOutcome> outcomes;
    for (const auto& [t, o] : all) {
      p.trial_indices.push_back(t);
      outcomes.push_back(*o);
    }
    p.outcomes = std::move(outcomes);
  }
  return merged;
}

std::string TrialOutcomeToJson(const TrialOutcome& o) {
  json j;
  json m = json::object();
  for (int i = 0; i < kMetricCount; ++i)
    if (std::isfinite(o.metrics[i])) m[std::string(MetricName(static_cast<Metric>(i)))] = o.metrics[i];
  j["metrics"] = std::move(m);
  j["lost"] = o.lost;
  j["diverged"] = o.diverged;
  if (o.error) j["error"] = o.error_message;
  j["steps"] = o.steps;
  j["particle_steps"] = o.particle_steps;
  j["wall_s"] = o.wall_s;
  if (!o.nees_micro.empty()) {
    j["nees_stride"] = o.nees_stride;
    j["nees_micro"] = o.nees_micro;
  }
  return j.dump();
}

Expected<TrialOutcome> TrialOutcomeFromJson(std::string_view text) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("metrics") || !j["metrics"].is_object())
    return InputError{"trial", "not a stored trial outcome", "bad_result"};
  TrialOutcome o;  // every metric NaN until read
  for (const auto& [name, value] : j["metrics"].items()) {
    const Metric m = MetricFromName(name);
    if (m == Metric::kCount || !value.is_number()) continue;  // a metric this build no longer has
    o.metrics[static_cast<int>(m)] = value.get<double>();
  }
  o.lost = j.value("lost", false);
  o.diverged = j.value("diverged", false);
  if (j.contains("error")) {
    o.error = true;
    o.error_message = j["error"].get<std::string>();
  }
  o.steps = j.value("steps", std::uint64_t{0});
  o.particle_steps = j.value("particle_steps", std::uint64_t{0});
  o.wall_s = j.value("wall_s", 0.0);
  if (j.contains("nees_micro") && j["nees_micro"].is_array()) {
    o.nees_stride = j.value("nees_stride", std::uint64_t{0});
    o.nees_micro = j["nees_micro"].get<std::vector<std::int64_t>>();
  }
  return o;
}

std::string ResultToJson(const JobResult& r) {
  ordered doc;
  doc["version"] = 1;
  doc["name"] = r.name;
  doc["seed"] = r.seed;
  doc["trials"] = r.trials;
  doc["sweep"] = r.sweep_method.empty()
                    ? ordered(nullptr)
                    : ordered{{"method", r.sweep_method}, {"reference", r.design.reference}};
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
    ordered diverged_flags = ordered::array(), error_flags = ordered::array();
    for (std::size_t k = 0; k < p.outcomes.size(); ++k) {
      const auto& o = p.outcomes[k];
      lost += o.lost;
      diverged += o.diverged;
      diverged_flags.push_back(o.diverged ? 1 : 0);
      error_flags.push_back(o.error ? ordered(o.error_message) : ordered(nullptr));
      if (o.error) {
        ++errors;
        if (error_messages.size() < 10)
          error_messages.push_back({{"trial", p.trial_indices[k]}, {"message", o.error_message}});
      }
    }
    pj["metrics"] = std::move(metrics);
    pj["failures"] = {{"lost", lost}, {"diverged", diverged}, {"errors", errors}};
    if (!error_messages.empty()) pj["errors"] = std::move(error_messages);
    if (ordered c = ConsistencyJson(r, p); !c.empty()) pj["consistency"] = std::move(c);
    if (!r.sweep_method.empty() && r.points.size() > 1 && i != r.design.reference &&
        r.design.reference < r.points.size()) {
      ordered paired = {{"reference", r.design.reference}};
      for (Metric m : r.metrics) {
        const PairedDifference d = Paired(p, r.points[r.design.reference], m);
        if (d.n == 0) continue;
        paired[std::string(MetricName(m))] = {{"n", d.n}, {"mean", Number(d.mean)},
                                              {"ci95", {Number(d.ci95_lo), Number(d.ci95_hi)}}};
      }
      pj["paired"] = std::move(paired);
    }
    per_trial["diverged"] = std::move(diverged_flags);
    per_trial["error"] = std::move(error_flags);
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
  if (r.sweep_method == "oat" || r.sweep_method == "morris") doc["sensitivity"] = SensitivityJson(r);
  doc["cancelled"] = r.cancelled;
  doc["engine"] = {{"version", r.engine.version},     {"git_revision", r.engine.git_revision},
                   {"build_type", r.engine.build_type}, {"compiler", r.engine.compiler},
                   {"cpu", r.engine.cpu},              {"threads", r.engine.threads},
                   {"simd", r.engine.simd}};
  doc["timing"] = {{"wall_s", r.wall_s}, {"peak_rss_bytes", r.peak_rss_bytes}};
  return doc.dump(2) + "\n";
}

std::string TrialsToCsv(const JobResult& r) {
  std::ostringstream out;
  out << "point,trial";
  // One column per parameter any point sets (a list sweep's points may set different ones), in
  // the order first met; a point that does not set it leaves the cell empty.
  std::vector<std::string> param_names;
  for (const PointResult& p : r.points)
    for (const auto& [path, value] : p.params)
      if (std::find(param_names.begin(), param_names.end(), path) == param_names.end())
        param_names.push_back(path);
  for (const auto& n : param_names) out << ',' << CsvField(n);
  for (Metric m : r.metrics) out << ',' << MetricName(m);
  // The per-trial `lost` metric is the lost flag: one column when the metric is reported.
  const bool lost_metric = std::find(r.metrics.begin(), r.metrics.end(), Metric::kLost) != r.metrics.end();
  out << (lost_metric ? "" : ",lost") << ",diverged,error,wall_s\n";
  char buf[64];
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const PointResult& p = r.points[i];
    for (std::size_t k = 0; k < p.outcomes.size(); ++k) {
      const auto& o = p.outcomes[k];
      out << i << ',' << p.trial_indices[k];
      for (const auto& name : param_names) {
        const auto it = std::find_if(p.params.begin(), p.params.end(),
                                     [&](const auto& kv) { return kv.first == name; });
        std::string v = it == p.params.end() ? "" : it->second;  // JSON: a string loses its quotes
        if (!v.empty() && v.front() == '"') {
          const json j = json::parse(v, nullptr, /*allow_exceptions=*/false);
          if (j.is_string()) v = j.get<std::string>();
        }
        out << ',' << CsvField(v);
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
      if (!lost_metric) out << ',' << o.lost;
      out << ',' << o.diverged << ',' << o.error << ',' << buf << '\n';
    }
  }
  return out.str();
}

std::string SummaryTable(const JobResult& r) {
  std::ostringstream out;
  char buf[256];
  // The localisation metrics, then the mapping ones when a point has them (grid-mapping).
  std::vector<Metric> shown = {Metric::kPositionRmse, Metric::kPositionP95, Metric::kHeadingRmse,
                               Metric::kNeesIn95, Metric::kLost};
  for (Metric m : {Metric::kMapKappa, Metric::kMapIou, Metric::kMapCoverage, Metric::kAteRmse}) {
    const bool any = std::any_of(r.points.begin(), r.points.end(), [m](const PointResult& p) {
      return Summarize(Values(p, m)).n > 0;
    });
    if (any) shown.push_back(m);
  }
  // Every point's params in full (the last column), so the points of a sweep can be told apart;
  // each metric's header carries its unit from the metric table.
  std::vector<std::string> params;
  for (const PointResult& p : r.points) {
    std::string text;
    for (const auto& [path, value] : p.params) text += (text.empty() ? "" : " ") + path + "=" + value;
    params.push_back(text.empty() ? "-" : text);
  }
  std::vector<std::string> headers;
  std::size_t width = 20;
  for (Metric m : shown) {
    const std::string unit(InfoOf(m).unit);
    headers.push_back(std::string(MetricName(m)) + (unit.empty() ? "" : " (" + unit + ")"));
    width = std::max(width, headers.back().size());
  }
  const int w = static_cast<int>(width);
  std::snprintf(buf, sizeof buf, "%-5s %7s", "point", "trials");
  out << buf;
  for (const std::string& h : headers) {
    std::snprintf(buf, sizeof buf, "  %*s", w, h.c_str());
    out << buf;
  }
  out << "    trials/s  params\n";
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const PointResult& p = r.points[i];
    std::snprintf(buf, sizeof buf, "%-5zu %7zu", i, p.outcomes.size());
    out << buf;
    for (Metric m : shown) {
      const Summary s = Summarize(Values(p, m));
      char cell[64];
      if (s.n == 0) {
        std::snprintf(cell, sizeof cell, "-");
      } else if (s.n == 1 || !std::isfinite(s.ci95_hi)) {
        std::snprintf(cell, sizeof cell, "%.4g", s.mean);
      } else {
        std::snprintf(cell, sizeof cell, "%.4g +- %.2g", s.mean, s.ci95_hi - s.mean);
      }
      std::snprintf(buf, sizeof buf, "  %*s", w, cell);
      out << buf;
    }
    std::snprintf(buf, sizeof buf, "  %10.3g  ", p.timing.trials_per_s);
    out << buf << params[i] << '\n';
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
