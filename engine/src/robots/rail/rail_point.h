#pragma once
// The rail robot's side of the runner's seam (runner/point_builder.h): its sweep-point builder and
// its built-in filters' table entries. Called by engine/src/robots/registry.cpp. Private to the
// engine (exposes nlohmann::json).
#include <vector>

#include "runner/point_builder.h"

namespace mcb {

// scenario: {"robot": "rail", "source": {...}, ...} at JSON pointer "/scenario";
// filter: {"type": "ekf", ...} at "/filter". Implemented in engine/src/robots/rail/rail_point.cpp.
Expected<TrialRunnerPtr> BuildRailPoint(const nlohmann::json& scenario,
                                        const nlohmann::json& filter, const BuildContext& ctx);
// The built-in filters' table entries of the rail robot.
std::vector<FilterInfo> RailFilterInfos();

}  // namespace mcb
