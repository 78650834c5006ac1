#pragma once
// The estimators table: every filter type the engine can run, per robot, with its parameter
// table and where it comes from (built in, or the plugin library that registered it). Spec
// validation ("unknown filter type ... did you mean"), `mcbench filters [--json]` and
// GET /v1/filters read this table; nothing lists filter types anywhere else.
//
// A registry is a value built once per process (CLI command or service) from the built-ins and
// the loaded plugins and passed down (no global state). Keys are (robot, type): the rail and
// planar robots both have an "ekf".
#include <any>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mcb/core/input_error.h"
#include "mcb/runner/param_table.h"

namespace mcb {

struct PluginEstimator;  // engine/plugin/: a loaded plugin's estimator (opaque here)

struct FilterInfo {
  std::string robot;   // "rail" | "planar"
  std::string type;    // "ekf", "particle", "planar-ukf", ...
  std::string doc;     // one line
  ParamTable params;
  std::string origin;  // "built-in", or the path of the plugin library
  // Set for plugin estimators: the plugin, and the robot's estimator maker
  // (PlanarEstimatorMaker or RailEstimatorMaker, estimator/*_estimator.h) that the robot's
  // point builder runs; std::any keeps this table robot-independent.
  std::shared_ptr<const PluginEstimator> plugin;
  std::any make_estimator;
};

class FilterRegistry {
 public:
  // The built-in filters of every robot.
  static FilterRegistry BuiltIn();

  // Adds an entry; an InputError when (robot, type) is already taken (naming who has it).
  std::optional<InputError> Add(FilterInfo info);

  const FilterInfo* Find(std::string_view robot, std::string_view type) const;
  std::vector<std::string> TypesFor(std::string_view robot) const;
  const std::vector<FilterInfo>& all() const { return filters_; }

 private:
  std::vector<FilterInfo> filters_;
};

}  // namespace mcb
