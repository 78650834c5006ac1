#pragma once
// The inverse sensor model of log-odds occupancy mapping (Thrun, Burgard and Fox, Probabilistic
// Robotics, ch. 9, Table 9.2), written once for every map layout: LogOddsMap (one flat array)
// and TiledLogOddsMap (copy-on-write tiles, the SLAM particles' maps) both integrate a scan with
// IntegrateScan below, so the two give the same cells for the same scan.
//
// Per beam of reading z < max range, along the cells the beam crosses (exact traversal,
// grid_ray.h): the cells the beam leaves before z get logit(miss_probability); the cell holding
// the point half a cell BEHIND the reading (range z + resolution / 2, a point exactly on a cell
// boundary taken as the cell behind it) gets logit(hit_probability); a cell the beam leaves
// between z and that point (the one holding the end point itself, when the point is in the
// next) gets nothing. This is Thrun's model (Table 9.2) with its obstacle thickness alpha = one
// cell placed behind the surface the beam reflects from, rather than centred on the reading: a
// range reading measures where matter begins, and the matter lies behind it. In a grid world,
// where every surface is a cell side, a beam normal to the surface then marks the right cell
// whenever its error is within half a cell; marking the cell holding the end point instead
// splits a surface's readings between the occupied cell and the free cell in front of it at
// any noise (measured from true poses: kappa 1.0 with exactly noise-free beams, 0.86 with
// 0.5 mm of noise). A reading >= max range marks its whole length free and no cell occupied; a
// NaN reading nothing. Values are clamped to [logit(clamp_min), logit(clamp_max)] (OctoMap's
// clamping, Hornung et al. 2013, which also gives the defaults).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

#include "mcb/core/input_error.h"
#include "mcb/robots/planar/grid_geometry.h"
#include "mcb/robots/planar/grid_ray.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

struct LogOddsMapParams {
  double hit_probability = 0.7;   // OctoMap defaults (Hornung et al. 2013, section 5)
  double miss_probability = 0.4;
  double clamp_min = 0.1192;
  double clamp_max = 0.971;
};

// The model's log odds, as the maps store them (float).
struct InverseSensorModel {
  float l_hit, l_miss, l_min, l_max;
  explicit InverseSensorModel(const LogOddsMapParams& p)
      : l_hit(Logit(p.hit_probability)),
        l_miss(Logit(p.miss_probability)),
        l_min(Logit(p.clamp_min)),
        l_max(Logit(p.clamp_max)) {}
  static float Logit(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }
};

// Adds one scan taken from `sensor` (map frame): ranges[i] along heading + angles_rad[i].
// cell(col, row) -> float&: the log odds of a cell inside the geometry. Precondition:
// ranges.size() == angles_rad.size().
template <class CellRef>
void IntegrateScan(const GridGeometry& geometry, const InverseSensorModel& model, const Pose2& sensor,
                   std::span<const double> ranges, std::span<const double> angles_rad,
                   double max_range_m, CellRef&& cell) {
  MCB_ASSERT(ranges.size() == angles_rad.size(), "one range per beam angle");
  constexpr double kOnBoundary_m = 1e-6;  // a point on a cell boundary: the cell behind it
  const Pose2 p = geometry.PoseInCells(sensor);
  const double res = geometry.resolution_m;
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const double z = ranges[i];
    if (!(z >= 0.0)) continue;  // NaN: no reading
    const bool hit = z < max_range_m;
    const double a = p.heading_rad + angles_rad[i];
    const double free_t = (hit ? z : max_range_m) / res;
    const double max_t = hit ? (z + 0.5 * res + kOnBoundary_m) / res : free_t;
    const double dx = std::cos(a), dy = std::sin(a);
    TraverseGrid(p.x_m, p.y_m, dx, dy, max_t, geometry.width, geometry.height,
                 [&](int col, int row, double, double t_exit) {
                   const bool end = hit && t_exit >= max_t;
                   if (!end && t_exit > free_t) return true;  // between the reading and the point
                   float& l = cell(col, row);
                   l = std::clamp(l + (end ? model.l_hit : model.l_miss), model.l_min, model.l_max);
                   return true;
                 });
  }
}

}  // namespace mcb
