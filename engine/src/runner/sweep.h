#pragma once
// Sweep expansion (DESIGN.md "Job spec", `sweep`): the spec's scenario and filter objects plus a
// sweep -> the list of points, each a complete scenario and filter with the swept values set.
// Private to the engine (exposes nlohmann::json). Errors point into /sweep.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "mcb/core/input_error.h"
#include "mcb/runner/sweep_design.h"

namespace mcb {

struct SweepPoint {
  // Dotted path -> JSON value text. A `list` point may also set the bare path "filter" or
  // "scenario" to a whole object, which replaces the spec's for that point (value: the object).
  std::vector<std::pair<std::string, std::string>> params;
  // Per params entry: the JSON pointer of the spec value it came from (/sweep/parameters/<path>,
  // /sweep/points/<i>/<path>, /sweep/center/<path>), where an error in that value is reported.
  std::vector<std::string> sources;
  nlohmann::json scenario;
  nlohmann::json filter;
  std::string origin = "";  // "/sweep/points/<i>" for a `list` point, else empty
};

struct SweepExpansion {
  std::string method;  // "" for a job without a sweep
  std::vector<SweepPoint> points;
  SweepDesign design;
};

Expected<SweepExpansion> ExpandSweep(const nlohmann::json& spec, const nlohmann::json& scenario,
                                     const nlohmann::json& filter, std::uint64_t seed,
                                     std::int64_t max_points);

}  // namespace mcb
