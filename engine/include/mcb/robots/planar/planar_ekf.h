#pragma once
// EKF localisation of the planar robot with known beacon identities (Thrun, Burgard & Fox,
// Probabilistic Robotics, Table 7.2, with the odometry motion model of Table 5.6 linearised in
// place of the velocity model; on velocity odometry (MRCLAM) the per-unit-time model of
// planar_motion_model.h). State (x_m, y_m, heading_rad) in the map frame, covariance P.
// Each sighting is a range-bearing measurement of a mapped beacon through the camera offset
// (optionally with the beacon's measured orientation), noise growing with range as in the
// particle filter's sensor model; a sighting whose NIS exceeds the gate is rejected.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "mcb/robots/planar/beacon_sensor_model.h"
#include "mcb/robots/planar/lab_calibrated_noise.h"
#include "mcb/robots/planar/planar_motion_model.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

struct PlanarEkfParams {
  // Noise defaults: the lab calibration (lab_calibrated_noise.h).
  MotionModelParams motion = LabCalibratedMotion();    // kOdometry, or kCombined (velocity on
                                                       // implausible odometry)
  BeaconSensorParams sensor = LabCalibratedSensor();  // sigmas, growth, max range,
                                                       // use_orientation (floor unused)
  double gate_nis = 13.8;        // chi-square gate on each sighting (2 dof: 99.9%)
  // Re-acquisition: after this many gated-out sightings in a row, P is multiplied by
  // reacquire_inflation at each further one, until a sighting passes (0: never). A consistent
  // filter gates a good sighting out with probability 0.1%, so three in a row (1e-9) means the
  // estimate is off and P too small to say so (an outlier let through); without it the gate
  // rejects the good sightings that would pull it back.
  int reacquire_after = 3;
  double reacquire_inflation = 2.0;
  std::array<double, 3> init_sigma{0.1, 0.1, 0.05};
  bool fitted_noise = true;  // as ParticleFilterParams::fitted_noise
  double fitted_sensor_scale = 3.0;
  double fitted_motion_scale = 4.0;
  bool fitted_correlation = true;  // the fit's serial correlation of sighting errors
  // The fit's turn noise per second and per radian turned (MrclamNoiseFit::odometry_turn_split);
  // false: per second only.
  bool fitted_turn_noise = false;
  // How that correlation is accounted for (sighting_correlation.h).
  CorrelationModel correlation_model = CorrelationModel::kDiscount;
  // Velocity odometry: estimate a slowly varying heading-rate bias as state (an AR(1) of
  // stationary sigma drift_sigma_radps and time constant drift_time_s; both set from the fit's
  // slow turn error, MrclamNoiseFit::odometry_correlation, on a fitted source; 0: off).
  bool heading_drift_state = false;
  double drift_sigma_radps = 0.0;
  double drift_time_s = 1.0;
  // Range-bearing sightings: estimate the camera's range calibration as state, range = r +
  // range_bias_m + offset + scale (r - camera_range_centre_m), offset and scale unit-variance
  // AR(1)s times camera_offset_sigma_m / camera_scale_sigma with time constant camera_time_s (0:
  // constant, a random effect). On a fitted source the sigmas and centre come from the fit's
  // robot-to-robot spread (MrclamNoiseFit::range_offset_spread_m, range_scale_spread).
  bool camera_range_state = false;
  double camera_offset_sigma_m = 0.0;
  double camera_scale_sigma = 0.0;
  double camera_range_centre_m = 0.0;
  double camera_time_s = 0.0;
  double camera_prior_scale = 1.0;  // factor on the fitted spread
  // Velocity odometry: estimate the odometry model's v_scale, w_scale and turn_per_m as state
  // (self-calibration): forward + sigma_v c_v v dt, turn + sigma_w c_w w dt + sigma_t c_t forward,
  // c unit-variance AR(1)s with time constant odometry_state_time_s (0: constant). On a fitted
  // source the sigmas come from the fit's robot-to-robot spread (MrclamNoiseFit::v_scale_spread,
  // w_scale_spread, turn_per_m_spread) times odometry_prior_scale.
  bool odometry_state = false;
  double v_scale_sigma = 0.0, w_scale_sigma = 0.0, turn_per_m_sigma = 0.0;
  double odometry_state_time_s = 0.0;
  double odometry_prior_scale = 1.0;
};

struct EkfUpdateReport {
  int used = 0, rejected = 0;
  double nis = 0.0;  // sum over accepted sightings
  int nis_dof = 0;
};

class PlanarEkf {
 public:
  PlanarEkf(const PlanarEkfParams& params, const BeaconMap& map, const Pose2& camera_in_base);
  void Init(const Pose2& pose);
  // Returns true when the odometry was used (false: commands this step).
  bool Predict(const PlanarStep& prev, const PlanarStep& cur);
  // time_s: the step's time, for the sightings' serial correlation (sensor.correlation).
  EkfUpdateReport Update(const BeaconSighting* sightings, int count, double time_s = 0.0);

  Pose2 mean() const { return {x_[0], x_[1], x_[2]}; }
  const Eigen::Matrix3d& covariance() const { return P_; }
  // heading_drift_state: the heading-rate bias estimate and its variance (0, 0 when off).
  double heading_drift_radps() const {
    return DriftStates() > 0 ? params_.drift_sigma_radps * extras_[0] : 0.0;
  }
  double heading_drift_variance() const {
    const double s = params_.drift_sigma_radps;
    return DriftStates() > 0 ? s * s * P_xx_(0, 0) : 0.0;
  }
  // camera_range_state: the range offset's estimate (m) and variance (0, 0 when off).
  double camera_offset_m() const {
    return LeadEstimate(DriftStates(), params_.camera_offset_sigma_m, CameraStates());
  }
  double camera_offset_variance() const {
    return LeadVariance(DriftStates(), params_.camera_offset_sigma_m, CameraStates());
  }
  // odometry_state: the estimate of w_scale's error and its variance (0, 0 when off).
  double w_scale_error() const {
    return LeadEstimate(LeadStates() - OdometryStates() + 1, params_.w_scale_sigma,
                        OdometryStates());
  }
  double w_scale_error_variance() const {
    return LeadVariance(LeadStates() - OdometryStates() + 1, params_.w_scale_sigma,
                        OdometryStates());
  }

 private:
  PlanarEkfParams params_;
  const BeaconMap& map_;
  Pose2 camera_in_base_;
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Identity();
  SightingMemory sighting_memory_;  // for sensor.correlation as a discount
  // Extra states appended to the pose: the state is (x_, extras_) with covariance [P_ P_px_;
  // P_px_' P_xx_]. extras_ holds the heading-rate drift first (heading_drift_state: one unit-
  // variance AR(1)), then the camera's range offset and scale (camera_range_state), the odometry's
  // v_scale, w_scale, turn_per_m (odometry_state), then, for sensor.correlation as state, the
  // unit-variance AR(1) range and bearing error of each landmark sighted so far
  // (landmark_error_state.h has the model).
  int DriftStates() const;  // 0 or 1
  int CameraStates() const;  // 0 or 2 (offset, scale), after the drift
  int OdometryStates() const;  // 0 or 3 (v_scale, w_scale, turn_per_m), after the camera's
  int LeadStates() const { return DriftStates() + CameraStates() + OdometryStates(); }
  // A leading state in its units (sigma times the unit-variance state), when its group is on.
  double LeadEstimate(int index, double sigma, int group_on) const {
    return group_on > 0 ? sigma * extras_[index] : 0.0;
  }
  double LeadVariance(int index, double sigma, int group_on) const {
    return group_on > 0 ? sigma * sigma * P_xx_(index, index) : 0.0;
  }
  // Velocity odometry with the drift or odometry states: measured v, w, the model's
  // displacement d and turn, their variances M.
  bool PredictWithDrift(double v, double w, double d, double turn, const Eigen::Vector2d& M,
                        double dt_s);
  void PropagateErrors(const Eigen::Matrix3d& G, double dt_s);
  int ErrorIndex(int id);  // index of the landmark's range error in extras_ (added if new)
  bool UpdateWithErrors(const Eigen::Matrix3d& H, const Eigen::Vector3d& nu,
                        const Eigen::Vector3d& R, int dim, int id, double range_m, double* nis);
  std::vector<int> error_ids_;  // landmark of each (range, bearing) pair
  Eigen::VectorXd extras_;
  Eigen::MatrixXd P_px_, P_xx_;
  int gated_run_ = 0;               // consecutive gated-out sightings
};

}  // namespace mcb
