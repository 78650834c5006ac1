#pragma once
// The likelihood-field laser model for the planar particle filter (Thrun, Burgard and Fox,
// Probabilistic Robotics, section 6.4, Table 6.3; nav2_amcl's and Beluga's `likelihood_field`).
// A beam's end point, projected from the particle's pose, is scored by its distance d to the
// nearest occupied cell of the map:
//   p(z | x) = z_hit N(d; 0, sigma_hit^2) + z_rand / max_range,
// with N the zero-mean Gaussian density (Thrun's prob(dist, sigma_hit), Beluga's amplitude); an
// end point outside the map has only the z_rand term. Beams reading max_range (no return) are
// skipped (Thrun, Table 6.3). A scan's beams multiply (their log-likelihoods add): Thrun's
// product, not nav2's ad-hoc 1 + sum p^3.
//
// Costs: the distance field (DistanceField: exact Euclidean distance transform of the occupied
// cells, stats/distance_transform.h) is computed once per map and job; the per-cell
// log-likelihood table (LikelihoodField) once per sweep point, from the field and the model's
// parameters; both are shared read-only by every trial. Per scan and particle a beam costs one
// table read: WeighScan brings the particles into the grid frame once (struct of arrays, in cell
// units), then adds each used beam's table value column by column (baseline, AVX2 and AVX-512
// variants with bit-identical results); the scratch is reused, so a scan allocates nothing.
//
// Beam subsampling is nav2's: with n beams and max_beams m < n, beams 0, s, 2s, ... (s = (n - 1)
// / (m - 1), integer division), at most m of them; m >= n (or m = 1 of 1) uses every beam.
// Geometry: the laser sits at the base origin (laser_simulator.h); units m, rad; frame: map.
#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "mcb/robots/planar/occupancy_grid.h"
#include "mcb/robots/planar/planar_particles.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

// Defaults: nav2_amcl's (z_hit 0.5, z_rand 0.5, sigma_hit 0.2 m, max_beams 60).
struct LikelihoodFieldParams {
  double z_hit = 0.5;
  double z_rand = 0.5;
  double sigma_hit_m = 0.2;
  int max_beams = 60;
};

// Distance (m) from the centre of every cell of a grid to the nearest occupied cell's centre
// (1e10 m when the grid has none), on the grid's geometry.
class DistanceField {
 public:
  explicit DistanceField(const OccupancyGrid& grid);

  const GridGeometry& geometry() const { return geometry_; }
  // Row-major, row 0 at the bottom (OccupancyGrid's layout).
  std::span<const double> distances_m() const { return distance_m_; }
  // The distance at the cell holding map point (x_m, y_m); negative outside the grid.
  double At(double x_m, double y_m) const;

 private:
  GridGeometry geometry_;
  std::vector<double> distance_m_;
};

// nav2's beam subsampling (see the top of this file): the beams of an n-beam scan that a model
// with max_beams >= 1 uses, ascending. The laser model and the SLAM scan matcher use it.
std::vector<int> SubsampledBeams(int n, int max_beams);

// One scan as the filter sees it: ranges[k] along angles_rad[k] in the base frame.
struct LaserScanView {
  const double* ranges = nullptr;
  std::span<const double> angles_rad;
  double max_range_m = 0.0;
};

struct LaserScratch {
  Eigen::ArrayXd gx, gy, gc, gs;  // the particles in the grid frame, cell units
  Eigen::ArrayXd scan_loglik;     // this scan's log-likelihood per particle
};

// The per-cell log-likelihood table of one sweep point (see the top of this file).
class LikelihoodField {
 public:
  // Precondition: params valid (z_hit, z_rand >= 0 with z_rand > 0 or z_hit > 0, sigma_hit_m >
  // 0, max_beams >= 1) and max_range_m > 0.
  LikelihoodField(std::shared_ptr<const DistanceField> field, const LikelihoodFieldParams& params,
                  double max_range_m);

  const LikelihoodFieldParams& params() const { return params_; }
  double max_range_m() const { return max_range_m_; }
  // log p(z | x) of an end point at map point (x_m, y_m).
  double LogLikelihoodAt(double x_m, double y_m) const;
  // log p of an end point at distance d_m from the nearest occupied cell (d_m < 0: outside).
  double LogLikelihoodOfDistance(double d_m) const;

  // The beams of an n-beam scan that are weighed (nav2's subsampling), ascending.
  std::vector<int> BeamsUsed(int n) const;

  // Adds the log-likelihood of `scan` (beams by max_beams, max-range readings skipped) to
  // particles.log_weight and to step_loglik (first: step_loglik is set, not added to). Returns
  // the number of beams weighed. heading_cos/sin: of the particles' headings.
  int WeighScan(const LaserScanView& scan, const Eigen::ArrayXd& heading_cos,
                const Eigen::ArrayXd& heading_sin, PlanarParticles& particles,
                Eigen::ArrayXd& step_loglik, bool first, LaserScratch& scratch) const;

 private:
  std::shared_ptr<const DistanceField> field_;
  LikelihoodFieldParams params_;
  double max_range_m_;
  // (width + 2) x (height + 2): the table with a one-cell border holding the outside value, so
  // that a clamped cell index never needs a branch.
  std::vector<double> padded_;
  double outside_;
};

}  // namespace mcb
