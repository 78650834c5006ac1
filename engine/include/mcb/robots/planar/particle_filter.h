#pragma once
// Monte Carlo localisation of the planar robot against a beacon map (Thrun, Burgard & Fox,
// Probabilistic Robotics, Table 8.2; augmented MCL Table 8.3; KLD-sampling, Fox 2003).
// Particles are a struct of arrays (planar_particles.h); each step is Predict (motion model) then
// Update (sightings -> weights, recovery, resampling when the effective sample size falls below
// resample_threshold * N). Every random number comes from the Rng& passed in (from
// kParallelParticles on, through streams keyed by words drawn from it). Once sized, a step
// allocates nothing (except when KLD-sampling changes the particle count, and TBB's task objects
// on the large-N path).
// Frames: map; units m, rad, s.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "mcb/core/random.h"
#include "mcb/robots/planar/beacon_sensor_model.h"
#include "mcb/robots/planar/camera_range_state.h"
#include "mcb/robots/planar/kld_sampling.h"
#include "mcb/robots/planar/landmark_error_state.h"
#include "mcb/robots/planar/lab_calibrated_noise.h"
#include "mcb/robots/planar/likelihood_field.h"
#include "mcb/robots/planar/planar_motion_model.h"
#include "mcb/robots/planar/particle_lineage.h"
#include "mcb/robots/planar/planar_particles.h"
#include "mcb/robots/planar/recovery.h"
#include "mcb/robots/planar/resample.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

class OccupancyGrid;

// One trial at large N uses every core of the job: from kParallelParticles particles on, the
// particle loops of a step (the move with its noise, the sightings' likelihoods, the
// post-resampling regularisation) run over fixed blocks of kParticleBlock particles in parallel,
// each block drawing its noise from a stream of its own (particle_blocks.h). The blocks depend on
// N only, so results are the same on any number of threads; below the threshold the filter draws
// everything from its one stream, in order. (Serial at any N: the other resampling schemes'
// draws, KLD-sampling, injections, spread recovery and the tempering's bisection.) 2^16: where a block's work (about 0.15 ms per pass
// of 2^14 particles) outweighs the tasks' overhead several times over.
inline constexpr Eigen::Index kParallelParticles = Eigen::Index{1} << 16;
inline constexpr Eigen::Index kParticleBlock = Eigen::Index{1} << 14;

enum class InitType { kPose, kGlobal };

struct InitParams {
  InitType type = InitType::kPose;
  std::array<double, 3> sigma{0.1, 0.1, 0.05};  // pose init: m, m, rad around the first pose
  double margin_m = 1.0;  // global init without a map: beacon bounds grown by this
};

// What the update weighs: the beacon sightings, the laser scans (likelihood field,
// likelihood_field.h), or both (their log-likelihoods add).
enum class PlanarSensors { kBeacons, kLaser, kBoth };

struct ParticleFilterParams {
  int particles = 1000;  // fixed count, or the maximum with KLD-sampling
  PlanarSensors sensors = PlanarSensors::kBeacons;
  LikelihoodFieldParams laser;  // the likelihood-field model (sensors kLaser, kBoth)
  // Noise defaults: the lab calibration (lab_calibrated_noise.h).
  MotionModelParams motion = LabCalibratedMotion();
  BeaconSensorParams sensor = LabCalibratedSensor();
  ResamplingScheme resampling = ResamplingScheme::kSystematic;
  double resample_threshold = 0.5;  // resample when ESS < this * N
  RecoveryParams recovery;
  KldParams adaptive;
  InitParams init;
  // Post-resampling regularisation: factor on the optimal kernel bandwidth (particle_filter.cpp,
  // Regularize); 0 = off. Half the bandwidth: on the linear-Gaussian check
  // (planar_consistency_test.cpp) the full one over-spreads and none under-spreads.
  double regularization = 0.5;
  // The reported covariance: the set's weighted spread plus the Monte Carlo covariance of its
  // mean, from the particles' families of common ancestors this many resamplings back
  // (particle_lineage.h); 0: the spread alone. 8: a lag in the flat middle of the choices (lab-sim
  // N = 300, seed 21, without tempering: ANEES 1.253, 1.240, 1.238, 1.251, 1.263 at lags 1, 4, 8,
  // 32, 256; the 1-D Kalman case matches the scatter of the mean at lags 1-8).
  int variance_lag = 8;
  // Progressive correction (tempering.h): when a step's sightings would take the effective
  // sample size below resample_threshold * N, apply their likelihood in stages that each keep
  // it there, resampling and regularising between them (so only with regularization > 0: without
  // the jitter a stage would re-weigh copies of the same particles). false: in one go.
  bool tempering = true;
  // On a source that fitted its noise (MRCLAM): use the fit for the sensor and velocity-odometry
  // fields (ApplyMrclamNoiseFit, mrclam_noise_fit.h); false: the fields as given.
  bool fitted_noise = true;
  double fitted_sensor_scale = 3.0;  // factor on the fitted sensor sigmas (held-out choice)
  // Factor on the fitted odometry noise variances: 3, re-chosen on robots 1-2 of MRCLAM dataset 6
  // by the held-out rule (README "MRCLAM runs") once tempering and variance_lag widened the
  // reported covariance by the Monte Carlo error of the mean (the EKF keeps 4).
  double fitted_motion_scale = 3.0;
  bool fitted_correlation = true;  // the fit's serial correlation of sighting errors
  // The fit's turn noise per second and per radian turned (MrclamNoiseFit::odometry_turn_split);
  // false: per second only.
  bool fitted_turn_noise = false;
  // How that correlation is accounted for (sighting_correlation.h).
  CorrelationModel correlation_model = CorrelationModel::kDiscount;
  // Range-bearing sightings: the camera's range offset and scale as a state shared by the
  // particles (camera_range_state.h); on a fitted source its prior is the fit's robot-to-robot
  // spread times camera_prior_scale. false: the fit's pooled range bias only.
  bool camera_range_state = false;
  double camera_time_s = 0.0;  // its time constant (0: constant)
  double camera_prior_scale = 1.0;
  CameraRangeModel camera;  // set from the fit (ignored unless camera_range_state)
};

// Where uniform poses come from (global init, uniform injection): the free cells of the grid
// when there is one, else the rectangle [x_lo, x_hi] x [y_lo, y_hi]. Heading uniform.
struct FreeSpace {
  const OccupancyGrid* grid = nullptr;  // not owned; outlives the filter
  double x_lo = 0.0, x_hi = 0.0, y_lo = 0.0, y_hi = 0.0;
  Pose2 Sample(Rng& rng) const;
};
// The grid if given, else the beacons' bounding box grown by margin_m.
FreeSpace MakeFreeSpace(const OccupancyGrid* grid, const BeaconMap& map, double margin_m);

struct PoseBelief {
  Pose2 mean;                   // weighted mean; heading: circular mean
  // The estimate's error covariance: spread + mean_error (mean_error zero with variance_lag 0).
  Eigen::Matrix3d covariance;
  Eigen::Matrix3d spread;       // the set's, weighted, heading deviations wrapped about the mean
  Eigen::Matrix3d mean_error;   // Monte Carlo covariance of the mean (particle_lineage.h)
};

struct UpdateReport {
  SightingCounts sightings;
  int beams = 0;           // laser beams weighed
  double ess = 0.0;        // before resampling
  bool resampled = false;
  bool recovered = false;  // spread or injection acted
  int stages = 1;          // likelihood stages of the progressive correction (1: none)
};

class PlanarParticleFilter {
 public:
  // `map`, the grid inside `free_space` and `laser_field` must outlive the filter. laser_field:
  // the likelihood field the laser scans are weighed in (needed when params.sensors uses the
  // laser; ignored otherwise).
  PlanarParticleFilter(const ParticleFilterParams& params, const BeaconMap& map,
                       const Pose2& camera_in_base, const FreeSpace& free_space,
                       const LikelihoodField* laser_field = nullptr);

  void InitAroundPose(const Pose2& pose, Rng& rng);
  void InitGlobal(Rng& rng);
  // Moves the particles from step `prev` to step `cur` (odometry and/or commands of prev; the
  // velocity-odometry model when prev has velocities, planar_motion_model.h).
  // Returns true when the odometry was used (false: velocity model this step).
  bool Predict(const PlanarStep& prev, const PlanarStep& cur, Rng& rng);
  // Ends by fixing the spread-recovery anchor (the mean of the updated set, when spread
  // recovery is configured), so what recovery does never depends on calls to Estimate().
  // time_s: the step's time, for the sightings' serial correlation (sensor.correlation; unused
  // when it is off). scan: this step's laser scan, or null; weighed when params.sensors uses the
  // laser (the sightings are ignored with kLaser). The recovery rules see the step's
  // log-likelihood per measurement (sightings and beams weighed).
  UpdateReport Update(const BeaconSighting* sightings, int count, Rng& rng, double time_s = 0.0,
                      const LaserScanView* scan = nullptr);
  // The weighted mean of the current set and its error covariance (PoseBelief): a pure
  // function of the particles, their weights and their ancestry (it only fills the cos/sin
  // cache of the headings).
  PoseBelief Estimate();

  const PlanarParticles& particles() const { return particles_; }
  const Eigen::ArrayXd& weights() const { return weight_; }
  const LikelihoodAverages& likelihood_averages() const { return averages_; }

 private:
  void EnsureTrig();
  PoseBelief Moments();  // mean and spread of the set (mean_error zero, covariance = spread)
  // The step's sightings on the log-weights: WeighSightings, or error_state_ (correlation as
  // state).
  SightingCounts Weigh(const BeaconSighting* sightings, int count, double time_s,
                       const VarianceFactors* factors);
  void Resample(Eigen::Index n_out, Rng& rng);
  void ResampleKld(Rng& rng);
  void Spread(const Pose2& around, Rng& rng);
  void Inject(double probability, const BeaconSighting* sightings, int count, Rng& rng);
  void ResetWeights();
  void Regularize(const Eigen::Matrix3d& covariance, Rng& rng);
  // Progressive correction of this step's weighing (tempering.h); returns the stages taken.
  int Temper(const BeaconSighting* sightings, int count, const VarianceFactors* factors, Rng& rng);
  static constexpr int kMaxTemperingStages = 16;  // the last takes what is left
  void UpdateSpreadAnchor();

  ParticleFilterParams params_;
  const BeaconMap& map_;
  const LikelihoodField* laser_field_;
  Pose2 camera_in_base_;
  FreeSpace free_space_;
  PlanarParticles particles_;
  Eigen::ArrayXd weight_;               // normalised weights of the current particles
  double ess_ = 0.0;                    // effective sample size of weight_
  Eigen::ArrayXd heading_cos_, heading_sin_;
  bool trig_valid_ = false;
  // The estimate's weighted sums of x, y, cos h, sin h, from the weights' normalisation (Update);
  // valid until the particles or their weights change.
  double mean_sums_[4] = {0.0, 0.0, 0.0, 0.0};
  bool mean_sums_valid_ = false;
  // Spread recovery scatters around this: the initial pose (pose init), else the mean of the
  // set after the last Init/Update.
  Pose2 spread_anchor_;
  LikelihoodAverages averages_;
  SightingMemory sighting_memory_;  // for sensor.correlation as a discount
  LandmarkErrorState error_state_;  // for sensor.correlation as state
  CameraRangeState camera_state_;   // for camera_range_state
  std::vector<BeaconSighting> corrected_;  // this step's sightings, ranges corrected by it
  // Scratch.
  std::vector<VarianceFactors> factors_;  // this step's, one per sighting
  MotionScratch motion_scratch_;
  SensorScratch sensor_scratch_;
  LaserScratch laser_scratch_;
  PlanarParticles gathered_;
  std::vector<int> ancestors_;
  std::vector<const BeaconSighting*> usable_;  // Inject: the step's usable sightings
  Eigen::ArrayXd cumulative_;
  KldBins bins_;
  Eigen::ArrayXd temper_base_, temper_lw_, temper_w_;  // Temper's columns
  ParticleLineage lineage_;  // configured when variance_lag > 0
};

}  // namespace mcb
