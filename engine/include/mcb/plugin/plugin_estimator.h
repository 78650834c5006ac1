#pragma once
// One estimator a plugin library registered (include/mcbench/estimator_plugin.h): the host's
// own copy of its definition (owned strings, the parameter table as the engine describes every
// estimator's parameters), its create / step / destroy functions and the library it came from.
//
// Made only by LoadPluginLibrary (plugin/plugin_library.h), which validated it. Shared
// (std::shared_ptr<const PluginEstimator>) by the filters registry and the factories that run it;
// the library stays loaded for the rest of the process (it is never dlclose'd), so the function
// pointers stay valid for as long as any copy exists.
#include <memory>
#include <string>
#include <vector>

#include "mcb/runner/filter_registry.h"
#include "mcb/runner/param_table.h"
#include "mcbench/estimator_plugin.h"

namespace mcb {

struct PluginEstimator {
  std::string type;   // e.g. "planar-ukf"
  std::string robot;  // "rail" | "planar"
  mcb_robot robot_id = MCB_ROBOT_PLANAR;
  std::string doc;
  // kDouble / kInt (default a double), kBool (default a bool), kEnum (default the value's name).
  ParamTable params;
  // (The defaults as the plugin receives values: PluginDefaults(params), runner/bound_params.h.)
  mcb_status (*create)(const mcb_create_args*, void**, mcb_error*) = nullptr;
  mcb_status (*step)(void*, const void*, mcb_belief*, mcb_error*) = nullptr;
  void (*destroy)(void*) = nullptr;
  std::string library_path;  // where it was loaded from (FilterInfo::origin)
};

// The filters-registry entry of a plugin estimator (origin = its library path).
FilterInfo ToFilterInfo(std::shared_ptr<const PluginEstimator> estimator);

}  // namespace mcb
