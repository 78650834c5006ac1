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
#include "mcb/runner/filter_registry.h"
#include "mcb/runner/trial.h"

namespace mcb {

struct BuildContext {
  const DataRoot& data;
  DataCache& cache;
  const FilterRegistry* filters = nullptr;  // null: the robot's built-in filters only
};

using TrialRunnerPtr = std::shared_ptr<const TrialRunner>;

// Hands a sweep point to its robot's builder (by /scenario/robot; an unknown robot is an
// InputError there). Implemented in engine/src/robots/registry.cpp, above the robots.
Expected<TrialRunnerPtr> BuildRobotPoint(const nlohmann::json& scenario,
                                         const nlohmann::json& filter, const BuildContext& ctx);

// Reads /filter/type and finds it among `robot`'s filters; an unknown type is an InputError at
// /filter/type that lists the robot's types (with a "did you mean").
Expected<const FilterInfo*> ResolveFilterType(const nlohmann::json& filter, std::string_view robot,
                                              const FilterRegistry& registry);
// A registry of just these entries (a point builder's default when BuildContext::filters is null).
FilterRegistry RegistryOf(std::vector<FilterInfo> infos);

}  // namespace mcb
