#pragma once
// Reader for the planar robot's recorded log (ENMT482 `data.csv`), DESIGN.md "Planar robot".
//
// Columns (by name, any order, extra columns ignored):
//   time_ns, velocity_command, rotation_command, map_x, map_y, map_theta,
//   odom_x, odom_y, odom_theta, beacon_id, beacon_x, beacon_y, beacon_theta
// Rows with the same time_ns form one step; each row with a beacon_id adds one sighting to its
// step (camera frame: x forward, y left, theta anticlockwise). Empty beacon columns mean no
// sighting. Rows of one step must agree on the pose/command columns, and time_ns must not
// decrease. time_s counts from the first row. Angles are wrapped into [-pi, pi).
//
// ParsePlanarLog gives the RAW run: `reference` is the SLAM pose as logged (all valid) and `odom`
// is the odometry in its own frame. PreparePlanarRun (robots/planar/reference_cleaning.h) brings the
// odometry into the map frame and cleans the reference; ReadPlanarLog does both.
//
// Bad input (missing column, non-number, wrong field count, a beacon row with only some beacon
// cells, time going backwards) returns an InputError naming "file:line" and the column.
#include <filesystem>
#include <string>
#include <string_view>

#include "mcb/core/input_error.h"
#include "mcb/core/csv_table.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

// The raw run of a parsed table (see above).
Expected<PlanarRun> ParsePlanarLog(const CsvTable& table);

// Parses text in memory (tests): raw run.
Expected<PlanarRun> ParsePlanarLogText(std::string_view text, std::string display_name);

// Reads `file`, parses it and prepares it (odometry in the map frame, reference cleaned with the
// default ReferenceCleaningOptions). `display_name` is what errors call the file.
Expected<PlanarRun> ReadPlanarLog(const std::filesystem::path& file, std::string display_name);

}  // namespace mcb
