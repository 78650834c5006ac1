#include "mcb/gate/gate_options.h"

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "mcb/stats/metric_table.h"
#include "core/field_reader.h"

namespace mcb::gate {
namespace {

using nlohmann::json;

std::vector<std::string> MetricNames(const GateOptions& options) {
  std::vector<std::string> names;
  for (const auto& m : options.metrics) names.push_back(m.name);
  return names;
}

std::string UnknownMetric(std::string_view name, const GateOptions& options) {
  std::string msg = "unknown metric \"" + std::string(name) + "\"";
  if (auto near = ClosestMatch(name, MetricNames(options)); !near.empty())
    msg += " (did you mean \"" + near + "\"?)";
  return msg;
}

}  // namespace

double Tolerance::Absolute(double baseline_value) const {
  return relative ? value * std::fabs(baseline_value) : value;
}

std::string Tolerance::ToString() const { return relative ? Num(value * 100.0) + "%" : Num(value); }

const GateMetric* GateOptions::Find(std::string_view name) const {
  for (const auto& m : metrics)
    if (m.name == name) return &m;
  return nullptr;
}

GateOptions DefaultGateOptions() {
  GateOptions o;
  for (const MetricInfo& m : MetricTable()) {
    GateMetric g;
    g.name = std::string(m.name);
    switch (m.better) {
      case Better::kLower: g.direction = Direction::kLowerIsBetter; break;
      case Better::kHigher: g.direction = Direction::kHigherIsBetter; break;
      case Better::kCloserToOne: g.direction = Direction::kCloserToOneIsBetter; break;
      case Better::kInformational: g.direction = Direction::kInformational; break;
    }
    if (m.better != Better::kInformational) g.tolerance = Tolerance{m.tolerance, m.relative};
    g.timing = m.kind == MetricKind::kTiming;
    o.metrics.push_back(std::move(g));
  }
  return o;
}

Expected<Tolerance> ParseTolerance(std::string_view text) {
  const std::string s(text);
  auto bad = [&] {
    return InputError{"tolerance", "\"" + s + "\" is not a tolerance; expected a non-negative number (absolute, "
                                       "e.g. 0.002) or a percentage (relative, e.g. 5%)"};
  };
  if (s.empty()) return bad();
  const bool relative = s.back() == '%';
  const std::string number = relative ? s.substr(0, s.size() - 1) : s;
  if (number.empty() || number.find_first_of(" \t") != std::string::npos) return bad();
  char* end = nullptr;
  const double v = std::strtod(number.c_str(), &end);
  if (end != number.c_str() + number.size() || !std::isfinite(v) || !(v >= 0.0)) return bad();
  return Tolerance{relative ? v / 100.0 : v, relative};
}

std::optional<InputError> ApplyToleranceOption(std::string_view option, GateOptions* options) {
  const auto eq = option.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    std::string msg(option);
    msg.append(": expected METRIC=VALUE, e.g. position_rmse=5%");
    return InputError{"--tolerance", msg};
  }
  const std::string_view name = option.substr(0, eq);
  auto tol = ParseTolerance(option.substr(eq + 1));
  if (!tol.ok()) {
    std::string where("--tolerance ");
    where.append(name);
    return InputError{where, tol.error().message};
  }
  for (auto& m : options->metrics)
    if (m.name == name) {
      m.tolerance = *tol;
      return std::nullopt;
    }
  return InputError{"--tolerance", UnknownMetric(name, *options)};
}

std::optional<InputError> ApplyGateFile(std::string_view text, const std::string& display_name,
                                        GateOptions* options) {
  const json doc = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object())
    return InputError{display_name, "not a JSON object (a gate file is {\"version\": 1, \"tolerances\": {...}})"};
  GateOptions out = *options;
  FieldReader r(doc, "");
  std::int64_t version = 0;
  r.Int("version", &version, 1, 1, /*required=*/true);
  r.Bool("fail_on_timing", &out.fail_on_timing);
  std::vector<std::string> ignore;
  r.StringList("ignore", &ignore);
  for (std::size_t i = 0; i < ignore.size(); ++i) {
    if (out.Find(ignore[i]) == nullptr) r.FailAt("ignore", i, UnknownMetric(ignore[i], out));
    out.ignore.insert(ignore[i]);
  }
  r.Accept("tolerances");
  if (const json* tols = r.Raw("tolerances"); tols != nullptr) {
    if (!tols->is_object()) r.Fail("tolerances", "expected an object {METRIC: tolerance}, got " + JsonTypeName(*tols));
    else
      for (const auto& [name, value] : tols->items()) {
        GateMetric* metric = nullptr;
        for (auto& m : out.metrics)
          if (m.name == name) metric = &m;
        if (metric == nullptr) {
          r.Fail("tolerances", UnknownMetric(name, out));
          break;
        }
        Expected<Tolerance> tol = InputError{};
        if (value.is_number()) tol = ParseTolerance(value.dump());
        else if (value.is_string()) tol = ParseTolerance(value.get<std::string>());
        else tol = InputError{"", "expected a number or a string such as \"5%\", got " + JsonTypeName(value)};
        if (!tol.ok()) {
          r.Fail("tolerances", name + ": " + tol.error().message);
          break;
        }
        metric->tolerance = *tol;
      }
  }
  if (auto err = r.Finish()) return InputError{display_name + ": " + err->where, err->message};
  *options = std::move(out);
  return std::nullopt;
}

}  // namespace mcb::gate
