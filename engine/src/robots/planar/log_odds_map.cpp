// Log-odds occupancy mapping (log_odds_map.h; Thrun, Burgard and Fox 2005, Table 9.1 and 9.2).
#include "mcb/robots/planar/log_odds_map.h"

#include <algorithm>
#include <cmath>

#include "mcb/core/input_error.h"
#include "mcb/robots/planar/grid_ray.h"

namespace mcb {
namespace {

float Logit(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }

}  // namespace

LogOddsMap::LogOddsMap(const OccupancyGrid& frame, LogOddsMapParams params)
    : geometry_(frame.geometry()),
      l_hit_(Logit(params.hit_probability)),
      l_miss_(Logit(params.miss_probability)),
      l_min_(Logit(params.clamp_min)),
      l_max_(Logit(params.clamp_max)),
      log_odds_(geometry_.cell_count(), 0.0F) {}

void LogOddsMap::Integrate(const Pose2& sensor, std::span<const double> ranges,
                           std::span<const double> angles_rad, double max_range_m) {
  MCB_ASSERT(ranges.size() == angles_rad.size(), "one range per beam angle");
  constexpr double kBehindSurface_m = 1e-6;
  const Pose2 p = geometry_.PoseInCells(sensor);
  const double res = geometry_.resolution_m;
  float* cells = log_odds_.data();
  const auto w = static_cast<std::size_t>(geometry_.width);
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const double z = ranges[i];
    if (!(z >= 0.0)) continue;  // NaN: no reading
    const bool hit = z < max_range_m;
    const double a = p.heading_rad + angles_rad[i];
    const double max_t = (hit ? z + kBehindSurface_m : max_range_m) / res;
    TraverseGrid(p.x_m, p.y_m, std::cos(a), std::sin(a), max_t, geometry_.width, geometry_.height,
                 [&](int col, int row, double, double t_exit) {
                   float& l = cells[static_cast<std::size_t>(row) * w + static_cast<std::size_t>(col)];
                   const bool end = hit && t_exit >= max_t;
                   l = std::clamp(l + (end ? l_hit_ : l_miss_), l_min_, l_max_);
                   return true;
                 });
  }
}

std::vector<double> LogOddsMap::Probabilities() const {
  std::vector<double> p(log_odds_.size());
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(log_odds_[i])));
  return p;
}

}  // namespace mcb
