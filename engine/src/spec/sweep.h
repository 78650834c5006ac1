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
  std::vector<std::pair<std::string, std::string>> params;  // dotted path -> JSON value text
  nlohmann::json scenario;
  nlohmann::json filter;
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
