#pragma once
// The "rbpf-slam" filter type of the planar robot: its parameter table (the one place its fields,
// ranges and docs are written; defaults are RbpfSlamParams's own) and its sweep-point builder.
// Private to the engine (exposes nlohmann::json); planar_point.cpp dispatches to it.
#include <nlohmann/json.hpp>

#include "runner/point_builder.h"

namespace mcb {

FilterInfo RbpfSlamFilterInfo();

Expected<TrialRunnerPtr> BuildRbpfSlamPoint(const nlohmann::json& scenario,
                                            const nlohmann::json& filter, const BuildContext& ctx);

}  // namespace mcb
