#pragma once
// Reader for the beacon map (ENMT482 `beacon_map.csv`): columns id, x, y, theta (map frame, m and
// rad; theta is wrapped into [-pi, pi) on load) and c00..c22, the row-major 3x3 covariance of
// (x, y, theta). Beacons come back sorted by id.
//
// Bad input returns an InputError naming "file:line" and the column: a missing column, a
// non-number, a non-integer or negative id, a duplicate id, a covariance that is not symmetric
// (to 1e-9 relative) or has a negative diagonal.
#include <filesystem>
#include <string>
#include <string_view>

#include "mcb/core/input_error.h"
#include "mcb/core/csv_table.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

Expected<BeaconMap> ParseBeaconMap(const CsvTable& table);
Expected<BeaconMap> ParseBeaconMapText(std::string_view text, std::string display_name);
Expected<BeaconMap> ReadBeaconMap(const std::filesystem::path& file, std::string display_name);

}  // namespace mcb
