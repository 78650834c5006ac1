#pragma once
// What each robot module gives the runner: one sweep point's scenario and filter (JSON, already
// expanded from the sweep and with bundled scenario names resolved) -> a TrialRunner, or the
// InputError naming the bad field. Building validates everything and loads/fits all data, so
// that running trials cannot fail on input. Private to the engine (exposes nlohmann::json).
#include <memory>
#include <nlohmann/json.hpp>

#include "mcb/core/data_cache.h"
#include "mcb/core/data_root.h"
#include "mcb/core/input_error.h"
#include "mcb/runner/trial.h"

namespace mcb {

struct BuildContext {
  const DataRoot& data;
  DataCache& cache;
};

using TrialRunnerPtr = std::shared_ptr<const TrialRunner>;

// scenario: {"robot": "rail", "source": {...}, ...} at JSON pointer "/scenario";
// filter: {"type": "ekf", ...} at "/filter". Implemented in engine/src/spec/rail_point.cpp.
Expected<TrialRunnerPtr> BuildRailPoint(const nlohmann::json& scenario,
                                        const nlohmann::json& filter, const BuildContext& ctx);
// Implemented in engine/src/spec/planar_point.cpp.
Expected<TrialRunnerPtr> BuildPlanarPoint(const nlohmann::json& scenario,
                                          const nlohmann::json& filter, const BuildContext& ctx);

}  // namespace mcb
