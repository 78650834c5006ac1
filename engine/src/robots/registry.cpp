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

namespace {

// The robots table: a new robot is one row (its name, its point builder, its built-in filters).
struct RobotEntry {
  const char* name;
  Expected<TrialRunnerPtr> (*build)(const json& scenario, const json& filter,
                                    const BuildContext& ctx);
  std::vector<FilterInfo> (*filters)();
};
constexpr RobotEntry kRobots[] = {
    {"rail", BuildRailPoint, RailFilterInfos},
    {"planar", BuildPlanarPoint, PlanarFilterInfos},
};

}  // namespace

FilterRegistry FilterRegistry::BuiltIn() {
  FilterRegistry r;
  for (const RobotEntry& robot : kRobots)
    for (FilterInfo& info : robot.filters()) r.Add(std::move(info));
  return r;
}

Expected<TrialRunnerPtr> BuildRobotPoint(const json& scenario, const json& filter,
                                         const BuildContext& ctx) {
  std::vector<std::string> names;
  std::string expected;
  for (const RobotEntry& robot : kRobots) {
    names.emplace_back(robot.name);
    expected += std::string(expected.empty() ? "" : " or ") + "\"" + robot.name + "\"";
  }
  if (!scenario.contains("robot"))
    return InputError{"/scenario/robot", "required field is missing; expected " + expected};
  const json& robot = scenario["robot"];
  for (const RobotEntry& entry : kRobots)
    if (robot == entry.name) return entry.build(scenario, filter, ctx);
  std::string msg = "unknown robot " + ShortDump(robot) + "; expected " + expected;
  if (robot.is_string())
    if (auto near = ClosestMatch(robot.get<std::string>(), names); !near.empty())
      msg += " (did you mean \"" + near + "\"?)";
  return InputError{"/scenario/robot", msg};
}

}  // namespace mcb
