// Sensitivity designs. One-at-a-time (OAT): every parameter varied alone around a center.
// Morris elementary effects: Morris, "Factorial sampling plans for preliminary computational
// experiments", Technometrics 33(2), 1991; levels p, step Delta = p / (2 (p - 1)), each
// trajectory a random base point on the p-level grid with x + Delta <= 1 and one step per
// parameter in random order, so r trajectories cost r (k + 1) points.
#include <algorithm>
#include <numeric>

#include "mcb/core/random.h"
#include "runner/sweep_parameter.h"

namespace mcb::sweep_internal {

using nlohmann::json;

namespace {

// `centered`: values[k] is the OAT center's unless k == varied (an error in it is reported at
// /sweep/center/<path>); otherwise every value comes from /sweep/parameters.
std::optional<InputError> AddPoint(SweepExpansion* out, const SweepPoint& base,
                                   const std::vector<Parameter>& params,
                                   const std::vector<json>& values, bool centered = false,
                                   std::size_t varied = static_cast<std::size_t>(-1)) {
  SweepPoint p{{}, {}, base.scenario, base.filter};
  for (std::size_t k = 0; k < params.size(); ++k) {
    if (auto err = SetPath(&p, params[k], values[k])) return err;
    p.params.emplace_back(params[k].path, values[k].dump());
    p.sources.push_back(centered && k != varied ? "/sweep/center/" + params[k].path : params[k].pointer);
  }
  out->points.push_back(std::move(p));
  return std::nullopt;
}

}  // namespace

Expected<SweepExpansion> ExpandOat(const json& sweep, const std::vector<Parameter>& params,
                                   const SweepPoint& base, std::int64_t max_points) {
  SweepExpansion out;
  const json* center = sweep.contains("center") ? &sweep["center"] : nullptr;
  if (center == nullptr || !center->is_object())
    return InputError{"/sweep/center", "method \"oat\" needs \"center\": {\"path\": value} for every parameter"};
  for (const auto& item : center->items()) {  // not a structured binding: clang 14 cannot capture one
    const std::string& path = item.key();
    const bool known = std::any_of(params.begin(), params.end(), [&](const Parameter& p) { return p.path == path; });
    if (!known) return InputError{"/sweep/center/" + path, "\"" + path + "\" is not one of the swept parameters"};
  }
  std::vector<json> c;
  for (const auto& p : params) {
    if (!center->contains(p.path))
      return InputError{"/sweep/center", "missing the center value of \"" + p.path + "\""};
    c.push_back((*center)[p.path]);
  }
  std::int64_t total = 1;
  for (const auto& p : params) total += static_cast<std::int64_t>(p.values.size());
  if (total > max_points)
    return InputError{"/sweep/parameters", "the design has more than " + std::to_string(max_points) +
                                               " points (the limit per job)", "too_large"};
  if (auto err = AddPoint(&out, base, params, c, /*centered=*/true)) return *err;
  for (std::size_t k = 0; k < params.size(); ++k) {
    for (const json& v : params[k].values) {
      if (v == c[k]) continue;
      std::vector<json> values = c;
      values[k] = v;
      out.design.oat.push_back({out.points.size(), k});
      if (auto err = AddPoint(&out, base, params, values, /*centered=*/true, k)) return *err;
    }
  }
  out.design.reference = 0;
  return out;
}

Expected<SweepExpansion> ExpandMorris(std::int64_t trajectories, std::int64_t levels,
                                      const std::vector<Parameter>& params,
                                      const SweepPoint& base, std::uint64_t seed,
                                      std::int64_t max_points) {
  SweepExpansion out;
  for (const auto& p : params) {
    if (!p.has_range && p.values.size() < 2)
      return InputError{p.pointer, "morris needs a range {\"min\", \"max\"} or at least two values"};
  }
  const std::int64_t k = static_cast<std::int64_t>(params.size());
  if (trajectories * (k + 1) > max_points)
    return InputError{"/sweep/trajectories", std::to_string(trajectories) + " trajectories x " +
                                                 std::to_string(k + 1) + " points exceed the limit of " +
                                                 std::to_string(max_points) + " points", "too_large"};
  const double p = static_cast<double>(levels);
  const double delta = p / (2.0 * (p - 1.0));
  // Base levels j / (p - 1) with j / (p - 1) + delta <= 1.
  std::vector<double> base_levels;
  for (std::int64_t j = 0; j < levels; ++j) {
    const double x = static_cast<double>(j) / (p - 1.0);
    if (x + delta <= 1.0 + 1e-12) base_levels.push_back(x);
  }
  Rng rng = MakeStream(seed, 0, Purpose::kSweep, /*substream=*/1);
  out.design.trajectories = static_cast<std::size_t>(trajectories);
  out.design.levels = static_cast<int>(levels);
  for (std::int64_t t = 0; t < trajectories; ++t) {
    std::vector<double> x(params.size());
    for (auto& xi : x) xi = base_levels[rng.Below(base_levels.size())];
    std::vector<std::size_t> order(params.size());
    std::iota(order.begin(), order.end(), 0);
    for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.Below(i)]);
    auto values_of = [&] {
      std::vector<json> v;
      for (std::size_t i = 0; i < params.size(); ++i) v.push_back(LevelValue(params[i], std::min(1.0, x[i])));
      return v;
    };
    if (auto err = AddPoint(&out, base, params, values_of())) return *err;
    for (std::size_t i : order) {
      const std::size_t from = out.points.size() - 1;
      x[i] += delta;
      if (auto err = AddPoint(&out, base, params, values_of())) return *err;
      out.design.morris.push_back({static_cast<std::size_t>(t), from, out.points.size() - 1, i, delta});
    }
  }
  out.design.reference = 0;
  return out;
}

}  // namespace mcb::sweep_internal
