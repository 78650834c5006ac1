// Sweep designs: full factorial grid; random sampling; Latin hypercube sampling (McKay, Beckman
// and Conover, Technometrics 21(2), 1979): each parameter's range cut into `samples` equal
// strata, one sample per stratum, strata paired across parameters by random permutations.
#include "runner/sweep.h"

#include <cmath>
#include <deque>
#include <numeric>

#include "mcb/core/random.h"
#include "core/field_reader.h"
#include "runner/bound_params.h"
#include "runner/sweep_parameter.h"

namespace mcb {
namespace sweep_internal {

using nlohmann::json;

std::optional<InputError> CheckPath(const std::string& path, const std::string& pointer) {
  const bool scenario = path.rfind("scenario.", 0) == 0, filter = path.rfind("filter.", 0) == 0;
  if (!scenario && !filter)
    return InputError{pointer, "parameter path \"" + path +
                                   "\" must start with \"filter.\" or \"scenario.\""};
  if (path.find("..") != std::string::npos || path.back() == '.')
    return InputError{pointer, "parameter path \"" + path + "\" has an empty component"};
  return std::nullopt;
}

// Sets a dotted path below the scenario or filter object, creating objects on the way; the
// bare path "filter" or "scenario" replaces that whole object.
std::optional<InputError> SetPath(SweepPoint* p, const Parameter& param, const json& value) {
  if (param.path == "filter" || param.path == "scenario") {
    (param.path == "filter" ? p->filter : p->scenario) = value;
    return std::nullopt;
  }
  const bool is_filter = param.path.rfind("filter.", 0) == 0;
  json* node = is_filter ? &p->filter : &p->scenario;
  std::string rest = param.path.substr(is_filter ? 7 : 9);
  while (true) {
    const auto dot = rest.find('.');
    const std::string key = rest.substr(0, dot);
    if (!node->is_object())
      return InputError{param.pointer, "cannot set \"" + param.path + "\": its parent is not an object"};
    if (dot == std::string::npos) {
      (*node)[key] = value;
      return std::nullopt;
    }
    node = &(*node)[key];
    if (node->is_null()) *node = json::object();
    rest = rest.substr(dot + 1);
  }
}

json ValueAt(const Parameter& p, double u) {  // u in [0, 1)
  if (!p.values.empty()) {
    const auto k = std::min(p.values.size() - 1, static_cast<std::size_t>(u * p.values.size()));
    return p.values[k];
  }
  double v = p.scale == Scale::kLog ? std::exp(std::log(p.min) + u * (std::log(p.max) - std::log(p.min)))
                                    : p.min + u * (p.max - p.min);
  if (p.integer) return static_cast<std::int64_t>(std::clamp(std::round(v), p.min, p.max));
  return v;
}

Expected<Parameter> ReadParameter(const std::string& path, const json& j, Method method) {
  Parameter p;
  p.path = path;
  p.pointer = "/sweep/parameters/" + path;
  if (auto err = CheckPath(path, p.pointer)) return *err;
  FieldReader r(j, p.pointer);
  r.Accept("values");
  r.Double("min", &p.min, -1e300, 1e300);
  r.Double("max", &p.max, -1e300, 1e300);
  r.Enum("scale", &p.scale, {{"linear", Scale::kLinear}, {"log", Scale::kLog}});
  r.Int("steps", &p.steps, 2, 1'000'000);
  if (auto err = r.Finish()) return *err;
  if (const json* values = r.Raw("values")) {
    if (!values->is_array() || values->empty())
      return InputError{p.pointer + "/values", "expected a non-empty array of values"};
    if (r.Has("min") || r.Has("max"))
      return InputError{p.pointer, "give either \"values\" or \"min\"/\"max\", not both"};
    p.values.assign(values->begin(), values->end());
    return p;
  }
  if (!r.Has("min") || !r.Has("max"))
    return InputError{p.pointer, "expected {\"values\": [...]} or {\"min\": .., \"max\": .., \"scale\": "
                                 "\"linear\"|\"log\"}"};
  if (!(p.min <= p.max))
    return InputError{p.pointer, "min " + Num(p.min) + " is greater than max " + Num(p.max)};
  if (p.scale == Scale::kLog && !(p.min > 0))
    return InputError{p.pointer + "/min", "log scale needs min > 0, got " + Num(p.min)};
  p.integer = j["min"].is_number_integer() && j["max"].is_number_integer();
  p.has_range = true;
  if (method == Method::kGrid || method == Method::kOat) {
    if (p.steps == 0)
      return InputError{p.pointer, "a grid over a range needs \"steps\" (>= 2); or give \"values\""};
    for (std::int64_t i = 0; i < p.steps; ++i) {
      const double u = static_cast<double>(i) / static_cast<double>(p.steps - 1);
      json v = ValueAt(p, std::min(u, 1.0));
      if (i == p.steps - 1) v = p.integer ? json(static_cast<std::int64_t>(p.max)) : json(p.max);
      p.values.push_back(v);
    }
    p.has_range = false;
  }
  return p;
}

json LevelValue(const Parameter& p, double u) {
  if (!p.values.empty()) {
    const auto k = static_cast<std::size_t>(std::lround(u * static_cast<double>(p.values.size() - 1)));
    return p.values[std::min(k, p.values.size() - 1)];
  }
  if (u >= 1.0) return p.integer ? json(static_cast<std::int64_t>(p.max)) : json(p.max);
  return ValueAt(p, u);
}

}  // namespace sweep_internal

using namespace sweep_internal;  // NOLINT: this file implements them
using nlohmann::json;

Expected<SweepExpansion> ExpandSweep(const json& spec, const json& scenario, const json& filter,
                                     std::uint64_t seed, std::int64_t max_points) {
  SweepExpansion out;
  if (!spec.contains("sweep")) {
    out.points.push_back(SweepPoint{{}, {}, scenario, filter});
    return out;
  }
  const json& sweep = spec["sweep"];
  FieldReader r(sweep, "/sweep");
  Method method = Method::kGrid;
  {
    std::vector<std::string> names;
    for (const MethodInfo& m : kSweepMethods) names.emplace_back(m.name);
    int index = -1;
    if (!r.Has("method")) r.Fail("method", "required field is missing");
    ReadEnumIndex(r, "method", names, &index);
    if (index >= 0) method = kSweepMethods[index].method;
  }
  std::int64_t samples = 0;
  r.Int("samples", &samples, 1, max_points);
  std::int64_t reference = 0;
  r.Int("reference", &reference, 0, max_points - 1);
  r.Accept("parameters");
  r.Accept("points");
  if (method == Method::kOat) r.Accept("center");
  std::int64_t trajectories = 10, levels = 4;  // Morris (1991): r = 10 is a common minimum
  if (method == Method::kMorris) {
    r.Int("trajectories", &trajectories, 2, 10000);
    r.Int("levels", &levels, 2, 1000);
  }
  if (auto err = r.Finish()) return *err;
  out.method = InfoOf(method).name;
  out.design.method = out.method;
  out.design.seed = seed;
  auto finish = [&]() -> Expected<SweepExpansion> {
    if (static_cast<std::size_t>(reference) >= out.points.size())
      return InputError{"/sweep/reference", "reference point " + std::to_string(reference) +
                                                " does not exist; the sweep has " +
                                                std::to_string(out.points.size()) + " points"};
    out.design.reference = static_cast<std::size_t>(reference);
    return out;
  };

  auto add_point = [&](std::vector<std::pair<const Parameter*, json>> values) -> std::optional<InputError> {
    SweepPoint p{{}, {}, scenario, filter};
    for (auto& [param, value] : values) {
      if (auto err = SetPath(&p, *param, value)) return err;
      p.params.emplace_back(param->path, value.dump());
      p.sources.push_back(param->pointer);
    }
    out.points.push_back(std::move(p));
    return std::nullopt;
  };

  if (method == Method::kList) {
    const json* points = r.Raw("points");
    if (points == nullptr || !points->is_array() || points->empty())
      return InputError{"/sweep/points", "method \"list\" needs \"points\": a non-empty array of "
                                         "{\"path\": value} objects"};
    if (r.Has("parameters"))
      return InputError{"/sweep/parameters", "method \"list\" takes \"points\", not \"parameters\""};
    if (static_cast<std::int64_t>(points->size()) > max_points)
      return InputError{"/sweep/points", std::to_string(points->size()) + " points exceed the limit of " +
                                             std::to_string(max_points), "too_large"};
    std::deque<Parameter> params;  // one per (point, path); a deque keeps addresses stable
    for (std::size_t i = 0; i < points->size(); ++i) {
      const json& pt = (*points)[i];
      const std::string where = "/sweep/points/" + std::to_string(i);
      if (!pt.is_object()) return InputError{where, "expected an object of {\"path\": value}"};
      // Keys come sorted, so a whole "filter" (or "scenario") is set before the dotted paths
      // below it: {"filter": {...}, "filter.particles": 100} replaces, then sets.
      std::vector<std::pair<const Parameter*, json>> values;
      for (const auto& [path, value] : pt.items()) {
        Parameter p;
        p.path = path;
        p.pointer = where + "/" + path;
        if (path == "filter" || path == "scenario") {
          if (!value.is_object())
            return InputError{p.pointer, "expected a whole " + path + " object (it replaces the spec's " + path +
                                             " for this point), got " + JsonTypeName(value)};
        } else if (auto err = CheckPath(path, p.pointer)) {
          return *err;
        }
        params.push_back(p);
        values.emplace_back(&params.back(), value);
      }
      if (auto err = add_point(std::move(values))) return *err;
      out.points.back().origin = where;
    }
    return finish();
  }

  const json* pj = r.Raw("parameters");
  if (pj == nullptr || !pj->is_object() || pj->empty())
    return InputError{"/sweep/parameters", "expected a non-empty object mapping dotted paths to "
                                           "{\"values\": [...]} or {\"min\", \"max\", \"scale\"}"};
  if (r.Has("points"))
    return InputError{"/sweep/points", "\"points\" goes with method \"list\" only"};
  std::vector<Parameter> params;
  for (const auto& [path, value] : pj->items()) {
    auto p = ReadParameter(path, value, method);
    if (!p.ok()) return p.error();
    params.push_back(std::move(*p));
    out.design.parameters.push_back(path);
  }
  if (method == Method::kOat || method == Method::kMorris) {
    if (r.Has("reference"))
      return InputError{"/sweep/reference", "oat and morris compare against their own design points"};
    if (r.Has("samples")) return InputError{"/sweep/samples", "\"samples\" goes with random or latin"};
    const SweepPoint base{{}, {}, scenario, filter};
    auto e = method == Method::kOat ? ExpandOat(sweep, params, base, max_points)
                                    : ExpandMorris(trajectories, levels, params, base, seed, max_points);
    if (!e.ok()) return e.error();
    e->method = out.method;
    e->design.method = out.method;
    e->design.parameters = out.design.parameters;
    e->design.seed = seed;
    return e;
  }

  if (method == Method::kGrid) {
    if (r.Has("samples")) return InputError{"/sweep/samples", "\"samples\" goes with random or latin"};
    std::int64_t total = 1;
    for (const auto& p : params) {
      total *= static_cast<std::int64_t>(p.values.size());
      if (total > max_points)
        return InputError{"/sweep/parameters", "the grid has more than " + std::to_string(max_points) +
                                                   " points (the limit per job)", "too_large"};
    }
    std::vector<std::size_t> index(params.size(), 0);
    for (std::int64_t n = 0; n < total; ++n) {
      std::vector<std::pair<const Parameter*, json>> values;
      for (std::size_t k = 0; k < params.size(); ++k) values.emplace_back(&params[k], params[k].values[index[k]]);
      if (auto err = add_point(std::move(values))) return *err;
      for (std::size_t k = params.size(); k-- > 0;) {  // last parameter fastest
        if (++index[k] < params[k].values.size()) break;
        index[k] = 0;
      }
    }
    return finish();
  }

  if (samples == 0) return InputError{"/sweep/samples", "method \"" + out.method + "\" needs \"samples\""};
  Rng rng = MakeStream(seed, 0, Purpose::kSweep);
  const auto n = static_cast<std::size_t>(samples);
  std::vector<std::vector<double>> u(params.size(), std::vector<double>(n));
  for (std::size_t k = 0; k < params.size(); ++k) {
    if (method == Method::kRandom) {
      for (auto& x : u[k]) x = rng.Uniform();
    } else {
      std::vector<std::size_t> perm(n);
      std::iota(perm.begin(), perm.end(), 0);
      for (std::size_t i = n; i > 1; --i) std::swap(perm[i - 1], perm[rng.Below(i)]);  // Fisher-Yates
      for (std::size_t i = 0; i < n; ++i)
        u[k][i] = (static_cast<double>(perm[i]) + rng.Uniform()) / static_cast<double>(n);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::pair<const Parameter*, json>> values;
    for (std::size_t k = 0; k < params.size(); ++k) values.emplace_back(&params[k], ValueAt(params[k], u[k][i]));
    if (auto err = add_point(std::move(values))) return *err;
  }
  return finish();
}

}  // namespace mcb
