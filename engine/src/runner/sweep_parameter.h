#pragma once
// One swept parameter of a sweep spec and the operations every design needs: reading it,
// mapping a unit coordinate to a value, and setting it in a point. Private to sweep*.cpp.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mcb/core/input_error.h"
#include "runner/sweep.h"

namespace mcb::sweep_internal {

enum class Method { kGrid, kList, kRandom, kLatin, kOat, kMorris };

// The sweep methods table: the spec's `sweep.method` names and what each does (README, Sweeps).
struct MethodInfo {
  const char* name;
  Method method;
  const char* doc;
};
inline constexpr MethodInfo kSweepMethods[] = {
    {"grid", Method::kGrid, "cartesian product of each parameter's values"},
    {"list", Method::kList, "the points given, each a set of paths (or whole filter/scenario)"},
    {"random", Method::kRandom, "samples drawn uniformly (linear or log) from each range"},
    {"latin", Method::kLatin, "Latin hypercube: one sample per stratum of each range"},
    {"oat", Method::kOat, "one parameter at a time around a center point"},
    {"morris", Method::kMorris, "Morris elementary effects on a grid of levels"},
};
inline const MethodInfo& InfoOf(Method m) {
  for (const MethodInfo& i : kSweepMethods)
    if (i.method == m) return i;
  return kSweepMethods[0];
}
enum class Scale { kLinear, kLog };

struct Parameter {
  std::string path;
  std::string pointer;               // /sweep/parameters/<path>
  std::vector<nlohmann::json> values;  // explicit values (grid/oat, or choices)
  bool has_range = false;
  double min = 0, max = 0;
  bool integer = false;              // min and max both integers: values stay integers
  Scale scale = Scale::kLinear;
  std::int64_t steps = 0;            // grid/oat over a range
};

std::optional<InputError> CheckPath(const std::string& path, const std::string& pointer);
Expected<Parameter> ReadParameter(const std::string& path, const nlohmann::json& j, Method method);
// Sets the parameter's dotted path in the point's scenario or filter, creating objects.
std::optional<InputError> SetPath(SweepPoint* p, const Parameter& param, const nlohmann::json& value);
// u in [0, 1): a stratum of the range, or one of the values (u * count).
nlohmann::json ValueAt(const Parameter& p, double u);
// u in [0, 1] inclusive: a level of the range (linear or log), or values[round(u (n - 1))].
nlohmann::json LevelValue(const Parameter& p, double u);

// One-at-a-time around sweep.center, and Morris trajectories (sensitivity_design.cpp).
Expected<SweepExpansion> ExpandOat(const nlohmann::json& sweep, const std::vector<Parameter>& params,
                                   const SweepPoint& base, std::int64_t max_points);
Expected<SweepExpansion> ExpandMorris(std::int64_t trajectories, std::int64_t levels,
                                      const std::vector<Parameter>& params,
                                      const SweepPoint& base, std::uint64_t seed,
                                      std::int64_t max_points);

}  // namespace mcb::sweep_internal
