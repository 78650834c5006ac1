#pragma once
// Rao-Blackwellised particle-filter SLAM with a scan-matching proposal (Grisetti, Stachniss and
// Burgard, "Improved techniques for grid mapping with Rao-Blackwellized particle filters", IEEE
// T-RO 2007; gmapping). Each particle carries a pose, its own log-odds map (TiledLogOddsMap:
// tiles shared copy-on-write between the copies a resample makes) and its path (a shared tree
// of the poses at the scans it processed, as gmapping's trajectory tree).
//
// A scan is processed when the odometry has moved linear_update_m or turned angular_update_rad
// since the last processed one (gmapping's linearUpdate / angularUpdate; the first scan always).
// Per particle i, with u = the odometry increment since then:
//   1. x* = the scan matcher's hill climb on the particle's map, of the scan's log-likelihood
//      plus the motion prior's log density (scan_matcher.h), started at the odometry's
//      prediction x_i (+) u (Grisetti 2007, section IV; gmapping starts it at a motion draw,
//      which is up to srt 0.5 m = 0.1 rad off at the defaults, farther than the matcher's one-cell
//      reach sees: measured, the draws' climbs drifted 0.3 m on noise-free data);
//   2. if the match is trusted (min_matched_fraction of the beams have some of the map's surface
//      in their window): the pose is drawn from the Gaussian proposal around x* and log w_i += log eta
//      (Grisetti eq. 12); else x_i ~ p(x | x_i, u), gmapping's motion model
//      (MotionModel::drawFromMotion: the increment's x, y and heading each get a zero-mean
//      Gaussian with sigma srr|dx| + str|dh| + 0.3 srr|dy|, srr|dy| + str|dh| + 0.3 srr|dx|,
//      stt|dh| + srt sqrt(dx^2 + dy^2); floored at 1e-3), and log w_i += the scan's
//      log-likelihood there (the plain proposal). The motion prior of step 1 is that model's
//      density. Diversity comes from the proposal's draws.
// Then, if the effective sample size 1 / sum w^2 < resample_threshold * N, the particles are
// resampled (systematic, Douc et al. 2005) and the weights reset; then every particle adds the
// scan to its map at its pose (inverse_sensor_model.h). The first scan only builds the maps.
//
// Estimate at any odometry pose: the weighted mean of x_i (+) (odometry increment since the last
// processed scan), heading by the circular mean. The map and path of the SLAM result: the
// particle of the largest weight (gmapping publishes its map). Draws: one Rng (the caller's
// stream), so a run is a pure function of the stream and the inputs. Bounded: N maps of the
// truth map's geometry at most (less by the tiles shared), one path node per particle and
// processed scan (shared by descendants); time per processed scan is linear in N.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "mcb/core/random.h"
#include "mcb/robots/planar/grid_geometry.h"
#include "mcb/robots/planar/inverse_sensor_model.h"
#include "mcb/robots/planar/planar_motion_model.h"
#include "mcb/robots/planar/planar_types.h"
#include "mcb/robots/planar/scan_matcher.h"
#include "mcb/robots/planar/tiled_log_odds_map.h"

namespace mcb {

// Defaults: 30 particles (the memory and time bound; gmapping's 30, TurtleBot3's 100), gmapping's
// resampleThreshold 0.5 and motion noise (srr 0.1, srt 0.2, str 0.1, stt 0.2), and a scan
// processed after 0.5 m or 0.25 rad (gmapping's linearUpdate 1.0 m and angularUpdate 0.5 rad
// mapped worse: chosen on lab-mapping seed 16 and confirmed on seed 1, 4 trials each, against
// half, 0.3x, 0.2x and twice the motion noise too; README Mapping has the figures). No
// temporalUpdate (gmapping's default).
// The motion model of the proposal's prior and of the plain draw. kGmapping: gmapping's
// (above: sigmas linear in the increment since the last processed scan, srr ... stt). kCalibrated:
// the planar calibration's odometry model (lab_calibrated_noise.h: the rot1-trans-rot2 alphas
// fitted on the lab run, the filters' and the simulator's), propagated to first order over every
// odometry step since the last processed scan (Feed), each step's scale bias taken out as the
// filters do: the increment is the de-biased composition and the Gaussian's covariance the
// propagated one (full 3 x 3, floored at 1 mm / 1 mrad).
enum class SlamMotionNoise { kGmapping, kCalibrated };

struct RbpfSlamParams {
  int particles = 30;
  double resample_threshold = 0.5;
  double linear_update_m = 0.5;
  double angular_update_rad = 0.25;
  double srr = 0.1, srt = 0.2, str = 0.1, stt = 0.2;
  SlamMotionNoise motion_noise = SlamMotionNoise::kGmapping;
  OdometryNoise calibrated;  // kCalibrated's model (the caller sets LabCalibratedOdometry())
  ScanMatchParams match;
  LogOddsMapParams mapper;
};

// A pose of a particle's path at a processed scan; parent: the pose at the previous one.
struct SlamPathNode {
  std::uint32_t scan = 0;
  Pose2 pose;
  std::shared_ptr<const SlamPathNode> parent;
};

class RbpfSlam {
 public:
  struct Particle {
    Pose2 pose;
    TiledLogOddsMap map;
    std::shared_ptr<const SlamPathNode> path;
  };

  // All particles start at `initial` (the map-frame pose at the first odometry reading) with
  // empty maps on `geometry`. beam_angles_rad: the laser's beams, base frame.
  RbpfSlam(const GridGeometry& geometry, const RbpfSlamParams& params,
           std::span<const double> beam_angles_rad, double max_range_m, const Pose2& initial,
           const Pose2& initial_odometry, Rng rng);

  // Scan `scan` (ranges: one per beam) taken at odometry pose `odometry`. Returns whether it
  // was processed (the update rule above). Allocation: path nodes and copied tiles only.
  // AddScan feeds its own odometry pose first.
  bool AddScan(std::uint32_t scan, const Pose2& odometry, std::span<const double> ranges);
  // The odometry pose of a step (in time order, between scans): kCalibrated accumulates its
  // increment and noise; kGmapping ignores it.
  void Feed(const Pose2& odometry);

  // The estimate at odometry pose `odometry` (see the top).
  Pose2 Estimate(const Pose2& odometry) const;
  // The particle of the largest weight.
  const Particle& Best() const;
  // Its path from the first processed scan on.
  std::vector<SlamPathNode> BestPath() const;

  const std::vector<Particle>& particles() const { return particles_; }
  // kCalibrated: the de-biased odometry increment fed since the last processed scan and its
  // propagated covariance (x, y, heading in the frame of that scan's odometry pose).
  const Pose2& calibrated_increment() const { return calibrated_u_; }
  const Eigen::Matrix3d& calibrated_covariance() const { return calibrated_cov_; }
  std::uint64_t processed_scans() const { return processed_; }
  std::uint64_t resamples() const { return resamples_; }
  double ess_sum() const { return ess_sum_; }  // over processed scans after the first

 private:
  Pose2 SampleMotion(const Pose2& from, const Pose2& u);
  double MotionLogDensity(const Pose2& from, const Pose2& u, const Pose2& to) const;

  RbpfSlamParams params_;
  ScanMatcher matcher_;
  std::vector<double> angles_;
  double max_range_m_;
  std::vector<Particle> particles_;
  Eigen::ArrayXd log_weight_, weight_, cumulative_;
  std::vector<int> ancestors_;
  Pose2 last_odometry_;  // at the last processed scan
  bool started_ = false;
  Rng rng_;
  std::uint64_t processed_ = 0, resamples_ = 0;
  double ess_sum_ = 0.0;
  // kCalibrated: the de-biased increment since the last processed scan and its covariance.
  Pose2 calibrated_u_;
  Eigen::Matrix3d calibrated_cov_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d calibrated_llt_ = Eigen::Matrix3d::Zero();  // its Cholesky factor L
  Eigen::Matrix3d calibrated_inv_ = Eigen::Matrix3d::Zero();
  double calibrated_log_det_ = 0.0;
  Pose2 last_fed_;
};

}  // namespace mcb
