// The simulated laser (laser_simulator.h): exact traversal (Amanatides and Woo 1987) and the
// beam model's mixture (Thrun, Burgard and Fox 2005, section 6.3).
#include "mcb/robots/planar/laser_simulator.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "mcb/core/input_error.h"
#include "mcb/core/random.h"
#include "mcb/robots/planar/grid_ray.h"

namespace mcb {
namespace {

constexpr double kTwoPow53Inv = 1.0 / 9007199254740992.0;
double ToUnit(std::uint64_t w) { return static_cast<double>(w >> 11) * kTwoPow53Inv; }          // [0, 1)
double ToOpenZero(std::uint64_t w) { return (static_cast<double>(w >> 11) + 1.0) * kTwoPow53Inv; }  // (0, 1]

}  // namespace

LaserSimulator::LaserSimulator(std::shared_ptr<const OccupancyGrid> world, LaserParams params)
    : world_(std::move(world)), params_(params) {
  MCB_ASSERT(world_ != nullptr && params_.beams > 0, "laser needs a world and beams");
  angles_.resize(static_cast<std::size_t>(params_.beams));
  const double step = params_.fov_rad / params_.beams;
  for (int i = 0; i < params_.beams; ++i) angles_[static_cast<std::size_t>(i)] = -0.5 * params_.fov_rad + (i + 0.5) * step;
  const double sum = params_.z_hit + params_.z_short + params_.z_max + params_.z_rand;
  MCB_ASSERT(sum > 0.0, "laser mixture weights must not all be 0");
  w_hit_ = params_.z_hit / sum;
  w_short_ = w_hit_ + params_.z_short / sum;
  w_max_ = w_short_ + params_.z_max / sum;
}

double LaserSimulator::TrueRange(const Pose2& sensor, double angle_rad) const {
  const OccupancyGrid& g = *world_;
  const Pose2 p = g.geometry().PoseInCells(sensor);  // sensor in the grid's frame, in cells
  const double res = g.resolution_m();
  const double a = p.heading_rad + angle_rad;
  const double max_t = params_.max_range_m / res;
  double hit_t = max_t;
  TraverseGrid(p.x_m, p.y_m, std::cos(a), std::sin(a), max_t, g.width(), g.height(),
               [&](int col, int row, double t_enter, double) {
                 if (g.CellAt(col, row) != OccupancyGrid::Cell::kOccupied) return true;
                 hit_t = t_enter;
                 return false;
               });
  return std::min(hit_t * res, params_.max_range_m);
}

void LaserSimulator::Scan(const Pose2& sensor, std::uint64_t seed, std::uint64_t trial,
                          std::uint32_t scan, std::span<double> ranges) const {
  MCB_ASSERT(ranges.size() == angles_.size(), "ranges must hold one value per beam");
  const double max_r = params_.max_range_m;
  for (std::size_t i = 0; i < angles_.size(); ++i) {
    const double truth = TrueRange(sensor, angles_[i]);
    const auto w = Philox4x64({i, scan, static_cast<std::uint64_t>(Purpose::kLaser), 0}, {seed, trial});
    const double u = ToUnit(w[0]);
    double z;
    if (u < w_hit_) {
      if (truth >= max_r) {
        z = max_r;  // nothing to return from: the hit component sits at max range
      } else {      // Box-Muller from words 1 and 2
        const double n = std::sqrt(-2.0 * std::log(ToOpenZero(w[1]))) *
                         std::cos(2.0 * std::numbers::pi * ToUnit(w[2]));
        z = std::clamp(truth + params_.sigma_hit_m * n, 0.0, max_r);
      }
    } else if (u < w_short_) {  // inverse CDF of the exponential truncated to [0, truth]
      const double l = params_.lambda_short_per_m;
      const double v = ToUnit(w[3]);
      z = l > 0.0 ? -std::log1p(-v * (1.0 - std::exp(-l * truth))) / l : v * truth;
      z = std::min(z, truth);
    } else if (u < w_max_) {
      z = max_r;
    } else {
      z = ToUnit(w[3]) * max_r;
    }
    ranges[i] = z;
  }
}

}  // namespace mcb
