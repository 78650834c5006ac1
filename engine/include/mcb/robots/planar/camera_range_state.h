#pragma once
// The camera's range calibration as a slowly varying state shared by all particles of the planar
// particle filter (a "shared" Kalman filter beside the particles, in the Schmidt manner: the
// state's cross-covariance with the pose is not kept). A range-bearing sighting's range is
//   r_obs = r + range_bias_m + sigma_o c_o + sigma_s c_s (r - centre_m) + noise,
// c = (c_o, c_s) two unit-variance AR(1)s with time constant time_s (0: constant, a random
// effect), sigma_o / sigma_s the prior: on MRCLAM the fit robots' robot-to-robot spread of the
// range offset and scale (MrclamNoiseFit::range_offset_spread_m, range_scale_spread). Before a
// step's sightings are weighed, each one's range is corrected by the state's mean, h m with h =
// (sigma_o, sigma_s (r_obs - centre_m)), and its range variance grows by h P h'; then the state
// takes the scalar Kalman update with the innovation against the particles' (prior) weighted mean
// predicted range, whose variance over the particles adds to the innovation's. The planar EKF
// carries the same model in its joint state (planar_ekf.h, camera_range_state).
#include <Eigen/Core>

#include "mcb/robots/planar/beacon_sensor_model.h"
#include "mcb/robots/planar/planar_particles.h"
#include "mcb/robots/planar/planar_types.h"
#include "mcb/robots/planar/sighting_correlation.h"

namespace mcb {

struct CameraRangeModel {
  double offset_sigma_m = 0.0;
  double scale_sigma = 0.0;
  double centre_m = 0.0;
  double time_s = 0.0;  // 0: constant
  bool Enabled() const { return offset_sigma_m > 0.0 || scale_sigma > 0.0; }
};

class CameraRangeState {
 public:
  void Reset(const CameraRangeModel& model);

  // Corrects sightings[0..count) in place (their range, along their own direction) and widens
  // factors[k].range by the state's uncertainty, then updates the state from them. The
  // particles (with their normalised weights; uniform when the sizes differ) are the step's
  // prediction, heading_cos / heading_sin their headings' cos and sin.
  void CorrectAndUpdate(const BeaconSensorParams& params, const BeaconMap& map,
                        const Pose2& camera_in_base, double time_s,
                        const PlanarParticles& particles, const Eigen::ArrayXd& weights,
                        const Eigen::ArrayXd& heading_cos, const Eigen::ArrayXd& heading_sin,
                        BeaconSighting* sightings, int count, VarianceFactors* factors);

  // The range correction h m at observed range r_obs, and the state's estimate (for tests).
  double Correction(double r_obs) const;
  const Eigen::Vector2d& mean() const { return mean_; }
  const Eigen::Matrix2d& covariance() const { return cov_; }

 private:
  Eigen::Vector2d H(double r_obs) const;
  CameraRangeModel model_;
  Eigen::Vector2d mean_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d cov_ = Eigen::Matrix2d::Identity();
  double time_s_ = 0.0;
  bool started_ = false;
};

}  // namespace mcb
