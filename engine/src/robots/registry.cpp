// The robot tables the runner's seam calls (runner/point_builder.h): FilterRegistry::BuiltIn(),
// the built-in filters of every robot (the rest of the registry is robot-independent,
// runner/filter_type.cpp), and BuildRobotPoint(), which hands a sweep point to its robot's
// builder. The only engine code that names every robot; its own target (mcb_robots), so that
// runner/ never includes a robot (DESIGN.md, "Arrows point down only").
#include "mcb/runner/filter_registry.h"
#include "core/field_reader.h"
#include "robots/planar/planar_point.h"
#include "robots/rail/rail_point.h"
#include "runner/point_builder.h"

namespace mcb {

using nlohmann::json;

FilterRegistry FilterRegistry::BuiltIn() {
  FilterRegistry r;
  for (auto infos : {RailFilterInfos(), PlanarFilterInfos()})
    for (FilterInfo& info : infos) r.Add(std::move(info));
  return r;
}

Expected<TrialRunnerPtr> BuildRobotPoint(const json& scenario, const json& filter,
                                         const BuildContext& ctx) {
  if (!scenario.contains("robot"))
    return InputError{"/scenario/robot", "required field is missing; expected \"rail\" or \"planar\""};
  const json& robot = scenario["robot"];
  if (robot == "rail") return BuildRailPoint(scenario, filter, ctx);
  if (robot == "planar") return BuildPlanarPoint(scenario, filter, ctx);
  std::string msg = "unknown robot " + ShortDump(robot) + "; expected \"rail\" or \"planar\"";
  if (robot.is_string())
    if (auto near = ClosestMatch(robot.get<std::string>(), {"rail", "planar"}); !near.empty())
      msg += " (did you mean \"" + near + "\"?)";
  return InputError{"/scenario/robot", msg};
}

}  // namespace mcb
