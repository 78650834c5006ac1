// Log-odds occupancy mapping (log_odds_map.h; Thrun, Burgard and Fox 2005, Table 9.1 and 9.2).
#include "mcb/robots/planar/log_odds_map.h"

#include <cmath>

namespace mcb {

LogOddsMap::LogOddsMap(const OccupancyGrid& frame, LogOddsMapParams params)
    : geometry_(frame.geometry()), model_(params), log_odds_(geometry_.cell_count(), 0.0F) {}

void LogOddsMap::Integrate(const Pose2& sensor, std::span<const double> ranges,
                           std::span<const double> angles_rad, double max_range_m) {
  float* cells = log_odds_.data();
  const auto w = static_cast<std::size_t>(geometry_.width);
  IntegrateScan(geometry_, model_, sensor, ranges, angles_rad, max_range_m, [&](int col, int row) -> float& {
    return cells[static_cast<std::size_t>(row) * w + static_cast<std::size_t>(col)];
  });
}

std::vector<double> LogOddsMap::Probabilities() const {
  std::vector<double> p(log_odds_.size());
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(log_odds_[i])));
  return p;
}

}  // namespace mcb
