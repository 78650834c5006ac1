#pragma once
// A recorded rail-robot run (DESIGN.md, "Rail robot"): one row every ~60 ms with the time, the
// commanded speed, the true position `range` (absent in test.csv) and the six range sensors.
// CSV columns: `,time,range,velocity_command,raw_ir1,raw_ir2,raw_ir3,raw_ir4,sonar1,sonar2`.
// Units: s, m, m/s; sonars in m, IR outputs in V. Position x is the distance to the wall at x = 0.
#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "mcb/core/input_error.h"

namespace mcb {

enum class RailSensor : int { kSonar1 = 0, kSonar2, kIr1, kIr2, kIr3, kIr4 };
inline constexpr int kRailSensorCount = 6;

// "sonar1", "sonar2", "ir1" .. "ir4" (the names specs use).
std::string_view RailSensorName(RailSensor s);
// The CSV column: "sonar1", "sonar2", "raw_ir1" .. "raw_ir4".
std::string_view RailSensorColumn(RailSensor s);
// False when `name` is not a rail sensor name.
bool RailSensorFromName(std::string_view name, RailSensor* out);
// Datasheet range [lo, hi] m (DESIGN.md): sonar1 0.02-4, sonar2 0.3-5, ir1 0.15-1.5,
// ir2 0.04-0.3, ir3 0.1-0.8, ir4 1-5.
std::array<double, 2> RailSensorSpecRange(RailSensor s);
inline bool IsIr(RailSensor s) { return static_cast<int>(s) >= static_cast<int>(RailSensor::kIr1); }

struct RailLog {
  std::string name;                  // display name used in messages ("training1.csv")
  std::vector<double> time_s;        // strictly increasing
  std::vector<double> range_m;       // true position; empty when the file has no `range` column
  std::vector<double> command_mps;   // velocity_command
  std::array<std::vector<double>, kRailSensorCount> reading;  // by RailSensor

  std::size_t size() const { return time_s.size(); }
  bool has_truth() const { return !range_m.empty(); }
  const std::vector<double>& of(RailSensor s) const { return reading[static_cast<int>(s)]; }
};

// Reads a rail CSV. Errors (InputError, code "bad_data") name the file and line: a missing
// column, a cell that is not a number, fewer than 2 rows, or time not increasing.
Expected<RailLog> ReadRailLog(const std::filesystem::path& file, std::string display_name);
// The same from text in memory (tests, uploads).
Expected<RailLog> ParseRailLog(std::string_view text, std::string display_name);

// Rows [first, last) of a log (for held-out splits); last is clamped to size().
RailLog SliceRailLog(const RailLog& log, std::size_t first, std::size_t last);

}  // namespace mcb
