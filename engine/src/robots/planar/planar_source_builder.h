#pragma once
// The planar scenario half of a sweep point: {"robot": "planar", "source": {...}, "events": [...]}
// at JSON pointer "/scenario" -> a PlanarSource, or the InputError naming the bad field.
// Validates every key of the scenario object. Implemented in planar_source_builder.cpp.
#include <memory>
#include <nlohmann/json.hpp>

#include "mcb/robots/planar/planar_source.h"
#include "runner/point_builder.h"

namespace mcb {

Expected<std::shared_ptr<const PlanarSource>> BuildPlanarSource(const nlohmann::json& scenario,
                                                                const BuildContext& ctx);

}  // namespace mcb
