#include "mcb/robots/planar/planar_log_reader.h"

#include <cmath>
#include <vector>

#include "mcb/core/angle.h"
#include "mcb/robots/planar/reference_cleaning.h"
#include "mcb/robots/planar/reference_scatter.h"

namespace mcb {
namespace {

constexpr const char* kPoseColumns[] = {"velocity_command", "rotation_command", "map_x", "map_y",
                                        "map_theta", "odom_x", "odom_y", "odom_theta"};
constexpr const char* kBeaconColumns[] = {"beacon_id", "beacon_x", "beacon_y", "beacon_theta"};

// "name:line" of a data row.
std::string Where(const CsvTable& table, std::size_t row) {
  return table.name() + ":" + std::to_string(table.LineOf(row));
}

}  // namespace

Expected<PlanarRun> ParsePlanarLog(const CsvTable& table) {
  auto time = table.Column("time_ns");
  if (!time) return time.error();
  std::vector<std::vector<double>> pose;
  for (const char* name : kPoseColumns) {
    auto col = table.Column(name);
    if (!col) return col.error();
    pose.push_back(std::move(*col));
  }
  std::vector<std::vector<double>> beacon;
  for (const char* name : kBeaconColumns) {
    auto col = table.Column(name, /*allow_empty=*/true);
    if (!col) return col.error();
    beacon.push_back(std::move(*col));
  }
  const std::vector<double>& t = *time;
  PlanarRun run;
  run.steps.reserve(table.rows());
  std::size_t step_row = 0;  // first row of the current step
  for (std::size_t row = 0; row < table.rows(); ++row) {
    const bool new_step = row == 0 || t[row] != t[step_row];
    if (row > 0 && t[row] < t[row - 1]) {
      return InputError{Where(table, row),
                        "column 'time_ns' decreases: " + Num(t[row]) + " after " + Num(t[row - 1]),
                        "bad_data"};
    }
    if (new_step) {
      step_row = row;
      PlanarStep s;
      s.time_s = (t[row] - t[0]) * 1e-9;
      s.v_cmd_mps = pose[0][row];
      s.w_cmd_radps = pose[1][row];
      s.reference = {pose[2][row], pose[3][row], WrapAngle(pose[4][row])};
      s.reference_valid = true;
      s.odom = {pose[5][row], pose[6][row], WrapAngle(pose[7][row])};
      s.first_sighting = static_cast<std::uint32_t>(run.sightings.size());
      run.steps.push_back(s);
    } else {
      for (std::size_t c = 0; c < pose.size(); ++c) {
        if (pose[c][row] != pose[c][step_row]) {
          return InputError{Where(table, row),
                            std::string("column '") + kPoseColumns[c] + "' differs from line " +
                                std::to_string(table.LineOf(step_row)) +
                                " of the same time_ns: " + Num(pose[c][row]) + " vs " +
                                Num(pose[c][step_row]),
                            "bad_data"};
        }
      }
    }
    int present = 0;
    for (const auto& col : beacon) present += std::isnan(col[row]) ? 0 : 1;
    if (present == 0) continue;
    const std::string where = Where(table, row);
    if (present != 4) {
      for (std::size_t c = 0; c < beacon.size(); ++c) {
        if (std::isnan(beacon[c][row])) {
          return InputError{where, std::string("column '") + kBeaconColumns[c] +
                                       "' is empty but other beacon columns are not "
                                       "(a sighting needs all four)",
                            "bad_data"};
        }
      }
    }
    const double id = beacon[0][row];
    if (!(id >= 0.0) || id != std::floor(id) || id > 1e6) {
      return InputError{where, "column 'beacon_id' is not a non-negative integer: " + Num(id),
                        "bad_data"};
    }
    run.steps.back().sighting_count++;
    run.sightings.push_back(BeaconSighting{static_cast<int>(id), beacon[1][row], beacon[2][row],
                                           WrapAngle(beacon[3][row])});
  }
  return run;
}

Expected<PlanarRun> ParsePlanarLogText(std::string_view text, std::string display_name) {
  auto table = CsvTable::Parse(text, std::move(display_name));
  if (!table) return table.error();
  return ParsePlanarLog(*table);
}

Expected<PlanarRun> ReadPlanarLog(const std::filesystem::path& file, std::string display_name) {
  auto table = CsvTable::Read(file, std::move(display_name));
  if (!table) return table.error();
  auto raw = ParsePlanarLog(*table);
  if (!raw) return raw.error();
  PlanarRun run = PreparePlanarRun(std::move(*raw), ReferenceCleaningOptions{});
  const ReferenceScatter scatter = EstimateReferenceScatter(run, ReferenceScatterOptions{});
  run.reference_error_known = scatter.residuals > 0;
  run.reference_covariance = scatter.covariance;
  return run;
}

}  // namespace mcb
