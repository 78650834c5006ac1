// The regression gate (gate.h). Paired differences under common random numbers follow the
// runner's comparison.h (Student t on per-trial differences); the unpaired path is Welch's
// interval with a Mann-Whitney p (two_sample.h).
#include "mcb/gate/gate.h"

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "mcb/gate/two_sample.h"
#include "mcb/stats/summary.h"
#include "mcb/core/nan.h"

namespace mcb::gate {
namespace {

using nlohmann::json;

std::string PointLabel(const std::vector<std::pair<std::string, std::string>>& params) {
  if (params.empty()) return "-";
  std::string s;
  for (const auto& [path, value] : params) s += (s.empty() ? "" : ", ") + path + "=" + value;
  return s;
}

// Params with their values normalised (parsed and dumped), so "300" and "300 " match.
std::vector<std::pair<std::string, std::string>> Normalised(const PointResult& p) {
  auto out = p.params;
  for (auto& [path, value] : out) {
    const json v = json::parse(value, nullptr, false);
    if (!v.is_discarded()) value = v.dump();
  }
  return out;
}

// The spec with the members the gate ignores removed (gate.h).
json WorldOf(const std::string& spec_json) {
  json spec = json::parse(spec_json, nullptr, false);
  if (!spec.is_object()) return json();
  for (const char* key : {"name", "threads", "filter", "trials", "seed", "metrics", "sweep"}) spec.erase(key);
  return spec;
}

// Per-trial values of `m`, transformed for the direction (|x - 1| for closer-to-one).
std::vector<double> Values(const PointResult& p, Metric m, Direction d) {
  std::vector<double> v;
  v.reserve(p.outcomes.size());
  for (const auto& o : p.outcomes) {
    const double x = o.Get(m);
    v.push_back(d == Direction::kCloserToOneIsBetter && !std::isnan(x) ? std::fabs(x - 1.0) : x);
  }
  return v;
}

double MeanOf(const std::vector<double>& v) {
  RunningMoments m;
  for (double x : v)
    if (!std::isnan(x)) m.Add(x);
  return m.mean();
}

bool AnyValue(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isnan(x)) return true;
  return false;
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
  return true;
}

// Sets the verdict of an accuracy row from the CI of current - baseline.
void Judge(GateRow& row, bool strict) {
  if (row.direction == Direction::kInformational) {
    row.verdict = Verdict::kInfo;
    return;
  }
  const double sign = row.direction == Direction::kHigherIsBetter ? -1.0 : 1.0;
  const double worse = sign * row.change;
  const double worse_lo = sign > 0 ? row.ci95_lo : -row.ci95_hi;
  const double worse_hi = sign > 0 ? row.ci95_hi : -row.ci95_lo;
  const double tol = row.tolerance_abs;
  if (worse_lo > tol) row.verdict = Verdict::kRegressed;
  else if (worse_hi < -tol) row.verdict = Verdict::kImproved;
  else if (std::fabs(worse) > tol) row.verdict = Verdict::kInconclusive;
  else row.verdict = Verdict::kPass;
  row.fails = row.verdict == Verdict::kRegressed || (strict && row.verdict == Verdict::kInconclusive && worse > tol);
}

void CompareMetric(const PointResult& b, const PointResult& c, Metric m, const GateMetric& gm, bool paired,
                   bool strict, GateRow row, std::vector<GateRow>* rows) {
  const std::vector<double> vb = Values(b, m, gm.direction), vc = Values(c, m, gm.direction);
  const bool has_b = AnyValue(vb), has_c = AnyValue(vc);
  if (!has_b && !has_c) return;
  row.baseline = MeanOf(Values(b, m, Direction::kLowerIsBetter));
  row.current = MeanOf(Values(c, m, Direction::kLowerIsBetter));
  row.change = row.current - row.baseline;
  row.change_rel = row.change / std::fabs(row.baseline);
  if (!has_b || !has_c) {
    row.verdict = has_b ? Verdict::kMissing : Verdict::kNew;
    row.fails = has_b && gm.direction != Direction::kInformational;
    rows->push_back(std::move(row));
    return;
  }
  const double base_t = MeanOf(vb);
  row.tolerance_abs = gm.tolerance.Absolute(base_t);
  if (paired && SameBits(vb, vc)) {
    row.method = Method::kIdentical;
    row.change = 0.0;
    row.change_rel = 0.0;
    row.ci95_lo = row.ci95_hi = 0.0;
    row.n = c.trial_indices.size();
  } else if (paired) {
    std::vector<double> diffs;
    for (std::size_t k = 0; k < vb.size(); ++k)
      if (!std::isnan(vb[k]) && !std::isnan(vc[k])) diffs.push_back(vc[k] - vb[k]);
    const Summary s = Summarize(diffs);
    row.method = Method::kPaired;
    row.n = s.n;
    row.ci95_lo = s.ci95_lo;
    row.ci95_hi = s.ci95_hi;
    if (gm.direction == Direction::kCloserToOneIsBetter) row.change = s.mean;  // of |x - 1|
  } else {
    const MeanDifference d = Welch(vc, vb);
    row.method = Method::kWelch;
    row.n = d.n_a;
    row.ci95_lo = d.ci95_lo;
    row.ci95_hi = d.ci95_hi;
    row.mann_whitney_p = MannWhitneyP(vc, vb);
    if (gm.direction == Direction::kCloserToOneIsBetter) row.change = d.mean;  // of |x - 1|
  }
  if (gm.direction == Direction::kCloserToOneIsBetter) row.change_rel = row.change / std::fabs(base_t);
  Judge(row, strict);
  rows->push_back(std::move(row));
}

// diverged / errors: fraction of trials, compared directly (no CI: a count is exact).
void CompareFailures(const PointResult& b, const PointResult& c, const GateMetric& gm, GateRow row,
                     std::vector<GateRow>* rows) {
  auto rate = [&](const PointResult& p) {
    std::size_t k = 0;
    for (const auto& o : p.outcomes) k += gm.name == "diverged" ? o.diverged : o.error;
    return p.outcomes.empty() ? 0.0 : static_cast<double>(k) / static_cast<double>(p.outcomes.size());
  };
  row.baseline = rate(b);
  row.current = rate(c);
  if (row.baseline == 0.0 && row.current == 0.0) return;
  row.method = Method::kCount;
  row.n = c.outcomes.size();
  row.change = row.current - row.baseline;
  row.change_rel = row.baseline > 0 ? row.change / row.baseline : kNaN;
  row.ci95_lo = row.ci95_hi = row.change;
  row.tolerance_abs = gm.tolerance.Absolute(row.baseline);
  Judge(row, false);
  rows->push_back(std::move(row));
}

void CompareTiming(double b, double c, const GateMetric& gm, bool fail_on_timing, GateRow row,
                   std::vector<GateRow>* rows) {
  if (!(b > 0.0) && !(c > 0.0)) return;
  row.baseline = b;
  row.current = c;
  row.method = Method::kRatio;
  if (!(b > 0.0) || !(c > 0.0)) {
    row.verdict = b > 0.0 ? Verdict::kMissing : Verdict::kNew;
    row.fails = fail_on_timing && b > 0.0;
    rows->push_back(std::move(row));
    return;
  }
  row.change = c / b;
  row.change_rel = row.change - 1.0;
  // A relative tolerance bounds the ratio (0.25: at least 0.75x); an absolute one the drop.
  const bool slower = gm.tolerance.relative ? row.change < 1.0 - gm.tolerance.value : b - c > gm.tolerance.value;
  const bool faster = gm.tolerance.relative ? row.change > 1.0 + gm.tolerance.value : c - b > gm.tolerance.value;
  row.tolerance_abs = gm.tolerance.relative ? gm.tolerance.value : gm.tolerance.value;
  row.verdict = slower ? Verdict::kRegressed : faster ? Verdict::kImproved : Verdict::kPass;
  row.fails = slower && fail_on_timing;
  rows->push_back(std::move(row));
}

std::vector<std::string> EngineDifferences(const EngineInfo& a, const EngineInfo& b) {
  std::vector<std::string> out;
  auto check = [&](const char* field, const std::string& x, const std::string& y) {
    if (x != y) out.push_back(std::string(field) + " \"" + x + "\" vs \"" + y + "\"");
  };
  check("cpu", a.cpu, b.cpu);
  check("build_type", a.build_type, b.build_type);
  check("compiler", a.compiler, b.compiler);
  check("git_revision", a.git_revision, b.git_revision);
  check("simd", a.simd, b.simd);
  if (a.threads != b.threads) out.push_back("threads " + std::to_string(a.threads) + " vs " + std::to_string(b.threads));
  return out;
}

}  // namespace

std::string VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kPass: return "pass";
    case Verdict::kImproved: return "improved";
    case Verdict::kInconclusive: return "inconclusive";
    case Verdict::kRegressed: return "regressed";
    case Verdict::kMissing: return "missing";
    case Verdict::kNew: return "new";
    case Verdict::kInfo: return "info";
  }
  return "?";
}

std::string MethodName(Method m) {
  switch (m) {
    case Method::kIdentical: return "identical";
    case Method::kPaired: return "paired";
    case Method::kWelch: return "welch";
    case Method::kCount: return "count";
    case Method::kRatio: return "ratio";
    case Method::kNone: return "none";
  }
  return "?";
}

Expected<GateReport> Compare(const JobResult& baseline, const JobResult& current, const CompareOptions& options) {
  if (baseline.points.empty()) return InputError{"baseline", "the result has no points", "bad_result"};
  if (current.points.empty()) return InputError{"current", "the result has no points", "bad_result"};
  const json wb = WorldOf(baseline.spec_json), wc = WorldOf(current.spec_json);
  if (wb != wc)
    return InputError{"spec", "mismatched specs: the results ran different worlds (baseline " + wb.dump() +
                                  ", current " + wc.dump() + "); the gate compares results of the same scenario",
                      "mismatched_specs"};
  GateReport report;
  const GateOptions& gate = options.gate;
  std::map<std::vector<std::pair<std::string, std::string>>, std::size_t> current_index;
  for (std::size_t i = 0; i < current.points.size(); ++i) current_index[Normalised(current.points[i])] = i;
  std::vector<bool> matched(current.points.size(), false);
  bool all_paired = baseline.seed == current.seed;
  for (const auto& bp : baseline.points) {
    const auto key = Normalised(bp);
    GateRow base_row;
    base_row.params = key;
    base_row.point = PointLabel(key);
    auto it = current_index.find(key);
    if (it == current_index.end()) {
      GateRow row = base_row;
      row.metric = "(point)";
      row.verdict = Verdict::kMissing;
      row.fails = true;
      report.rows.push_back(row);
      report.warnings.push_back("point " + base_row.point + " of the baseline is missing from the current result");
      continue;
    }
    matched[it->second] = true;
    const PointResult& cp = current.points[it->second];
    const bool paired = baseline.seed == current.seed && bp.trial_indices == cp.trial_indices;
    all_paired = all_paired && paired;
    for (const auto& gm : gate.metrics) {
      if (gate.ignore.count(gm.name) > 0) continue;
      GateRow row = base_row;
      row.metric = gm.name;
      row.direction = gm.direction;
      row.tolerance = gm.tolerance;
      row.timing = gm.timing;
      if (gm.timing) {
        const bool tps = gm.name == "trials_per_s";
        CompareTiming(tps ? bp.timing.trials_per_s : bp.timing.particle_steps_per_s,
                      tps ? cp.timing.trials_per_s : cp.timing.particle_steps_per_s, gm, gate.fail_on_timing, row,
                      &report.rows);
      } else if (gm.name == "diverged" || gm.name == "errors") {
        CompareFailures(bp, cp, gm, row, &report.rows);
      } else if (const Metric m = MetricFromName(gm.name); m != Metric::kCount) {
        CompareMetric(bp, cp, m, gm, paired, options.strict, row, &report.rows);
      }
    }
  }
  for (std::size_t i = 0; i < current.points.size(); ++i) {
    if (matched[i]) continue;
    GateRow row;
    row.params = Normalised(current.points[i]);
    row.point = PointLabel(row.params);
    row.metric = "(point)";
    row.verdict = Verdict::kNew;
    report.rows.push_back(row);
    report.warnings.push_back("point " + row.point + " is new in the current result (not in the baseline)");
  }
  report.paired = all_paired;
  if (!all_paired)
    report.warnings.push_back("the results did not run the same trials (seed " + std::to_string(baseline.seed) +
                              " vs " + std::to_string(current.seed) +
                              " or different trial indices): accuracy compared by Welch's t (unpaired)");
  if (const auto diffs = EngineDifferences(baseline.engine, current.engine); !diffs.empty()) {
    std::string w = "timings from different machines or builds are not comparable (";
    for (std::size_t i = 0; i < diffs.size(); ++i) w += (i ? "; " : "") + diffs[i];
    report.warnings.push_back(w + ")");
    report.timings_comparable = false;
  }
  if (baseline.cancelled || current.cancelled) report.warnings.push_back("a result was cancelled before every trial ran");
  for (const auto& row : report.rows) {
    if (row.timing && row.verdict == Verdict::kRegressed) ++report.timing_regressions;
    if (!row.timing && row.fails) ++report.regressions;
    report.failed = report.failed || row.fails;
  }
  if (report.timing_regressions > 0 && !gate.fail_on_timing)
    report.warnings.push_back(std::to_string(report.timing_regressions) +
                              " timing regression(s) beyond tolerance: warning only (use --fail-on-timing to fail)");
  return report;
}

}  // namespace mcb::gate
