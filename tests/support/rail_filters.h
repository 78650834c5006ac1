#pragma once
// The rail EKF the rail tests start from: the report's choice of sensors (sonar1, ir3, ir4).
#include <nlohmann/json.hpp>

namespace mcb::testing {

inline const nlohmann::json kRailEkf = {{"type", "ekf"}, {"sensors", {"sonar1", "ir3", "ir4"}}};

}  // namespace mcb::testing
