#include "mcb/robots/planar/beacon_map_reader.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "mcb/core/angle.h"

namespace mcb {

Expected<BeaconMap> ParseBeaconMap(const CsvTable& table) {
  const char* names[] = {"id",  "x",   "y",   "theta", "c00", "c01", "c02",
                         "c10", "c11", "c12", "c20",   "c21", "c22"};
  std::vector<std::vector<double>> cols;
  for (const char* name : names) {
    auto col = table.Column(name);
    if (!col) return col.error();
    cols.push_back(std::move(*col));
  }
  BeaconMap map;
  for (std::size_t row = 0; row < table.rows(); ++row) {
    const std::string where = table.name() + ":" + std::to_string(table.LineOf(row));
    const double id = cols[0][row];
    if (!(id >= 0.0) || id != std::floor(id) || id > 1e6)
      return InputError{where, "column 'id' is not a non-negative integer: " + Num(id), "bad_data"};
    Beacon b;
    b.id = static_cast<int>(id);
    if (map.Find(b.id) != nullptr)
      return InputError{where, "column 'id' repeats beacon " + std::to_string(b.id), "bad_data"};
    b.pose = {cols[1][row], cols[2][row], WrapAngle(cols[3][row])};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) b.covariance(r, c) = cols[4 + 3 * r + c][row];
    for (int r = 0; r < 3; ++r) {
      if (!(b.covariance(r, r) >= 0.0)) {
        return InputError{where, std::string("column '") + names[4 + 4 * r] +
                                     "' (a variance) is negative: " + Num(b.covariance(r, r)),
                          "bad_data"};
      }
      for (int c = r + 1; c < 3; ++c) {
        const double a = b.covariance(r, c), t = b.covariance(c, r);
        if (std::abs(a - t) > 1e-9 * std::max({1e-12, std::abs(a), std::abs(t)})) {
          return InputError{where, std::string("columns '") + names[4 + 3 * r + c] + "' and '" +
                                       names[4 + 3 * c + r] + "' differ (covariance must be "
                                       "symmetric): " + Num(a) + " vs " + Num(t),
                            "bad_data"};
        }
      }
    }
    map.beacons.push_back(b);
  }
  std::sort(map.beacons.begin(), map.beacons.end(),
            [](const Beacon& a, const Beacon& b) { return a.id < b.id; });
  return map;
}

Expected<BeaconMap> ParseBeaconMapText(std::string_view text, std::string display_name) {
  auto table = CsvTable::Parse(text, std::move(display_name));
  if (!table) return table.error();
  return ParseBeaconMap(*table);
}

Expected<BeaconMap> ReadBeaconMap(const std::filesystem::path& file, std::string display_name) {
  auto table = CsvTable::Read(file, std::move(display_name));
  if (!table) return table.error();
  return ParseBeaconMap(*table);
}

}  // namespace mcb
