#pragma once
// The planar robot's side of the runner's seam (runner/point_builder.h): its sweep-point builder and
// its built-in filters' table entries. Called by engine/src/robots/registry.cpp. Private to the
// engine (exposes nlohmann::json).
#include <vector>

#include "runner/point_builder.h"

namespace mcb {

// scenario {"robot": "planar", ...}, filter as for the rail robot. Implemented in
// engine/src/robots/planar/planar_point.cpp.
Expected<TrialRunnerPtr> BuildPlanarPoint(const nlohmann::json& scenario,
                                          const nlohmann::json& filter, const BuildContext& ctx);
// The built-in filters' table entries of the planar robot.
std::vector<FilterInfo> PlanarFilterInfos();

}  // namespace mcb
