// Rail CSV reader on top of CsvTable (which reports file:line for malformed cells).
#include "mcb/robots/rail/rail_log.h"

#include <algorithm>
#include <cmath>

#include "mcb/core/csv_table.h"

namespace mcb {
namespace {

constexpr std::string_view kNames[kRailSensorCount] = {"sonar1", "sonar2", "ir1",
                                                       "ir2",    "ir3",    "ir4"};
constexpr std::string_view kColumns[kRailSensorCount] = {"sonar1",  "sonar2",  "raw_ir1",
                                                         "raw_ir2", "raw_ir3", "raw_ir4"};
constexpr std::array<double, 2> kSpec[kRailSensorCount] = {{0.02, 4.0}, {0.3, 5.0}, {0.15, 1.5},
                                                           {0.04, 0.3}, {0.1, 0.8}, {1.0, 5.0}};

Expected<RailLog> FromTable(const CsvTable& table) {
  RailLog log;
  log.name = table.name();
  auto time = table.Column("time");
  if (!time) return time.error();
  log.time_s = std::move(*time);
  auto command = table.Column("velocity_command");
  if (!command) return command.error();
  log.command_mps = std::move(*command);
  if (table.HasColumn("range")) {
    auto range = table.Column("range");
    if (!range) return range.error();
    log.range_m = std::move(*range);
  }
  for (int i = 0; i < kRailSensorCount; ++i) {
    auto col = table.Column(kColumns[i]);
    if (!col) return col.error();
    log.reading[i] = std::move(*col);
  }
  if (log.size() < 2)
    return InputError{table.name(), "a rail run needs at least 2 rows, got " +
                                        std::to_string(log.size()), "bad_data"};
  for (std::size_t r = 1; r < log.size(); ++r) {
    if (!(log.time_s[r] > log.time_s[r - 1]))
      return InputError{table.name() + ":" + std::to_string(table.LineOf(r)),
                        "column 'time' must increase: " + Num(log.time_s[r]) + " after " +
                            Num(log.time_s[r - 1]), "bad_data"};
  }
  return log;
}

}  // namespace

std::string_view RailSensorName(RailSensor s) { return kNames[static_cast<int>(s)]; }
std::string_view RailSensorColumn(RailSensor s) { return kColumns[static_cast<int>(s)]; }
std::array<double, 2> RailSensorSpecRange(RailSensor s) { return kSpec[static_cast<int>(s)]; }

bool RailSensorFromName(std::string_view name, RailSensor* out) {
  for (int i = 0; i < kRailSensorCount; ++i) {
    if (kNames[i] == name) {
      *out = static_cast<RailSensor>(i);
      return true;
    }
  }
  return false;
}

Expected<RailLog> ReadRailLog(const std::filesystem::path& file, std::string display_name) {
  auto table = CsvTable::Read(file, std::move(display_name));
  if (!table) return table.error();
  return FromTable(*table);
}

Expected<RailLog> ParseRailLog(std::string_view text, std::string display_name) {
  auto table = CsvTable::Parse(text, std::move(display_name));
  if (!table) return table.error();
  return FromTable(*table);
}

RailLog SliceRailLog(const RailLog& log, std::size_t first, std::size_t last) {
  last = std::min(last, log.size());
  first = std::min(first, last);
  auto cut = [&](const std::vector<double>& v) {
    return v.empty() ? v : std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(first),
                                               v.begin() + static_cast<std::ptrdiff_t>(last));
  };
  RailLog out;
  out.name = log.name + "[" + std::to_string(first) + ":" + std::to_string(last) + "]";
  out.time_s = cut(log.time_s);
  out.range_m = cut(log.range_m);
  out.command_mps = cut(log.command_mps);
  for (int i = 0; i < kRailSensorCount; ++i) out.reading[i] = cut(log.reading[i]);
  return out;
}

}  // namespace mcb
