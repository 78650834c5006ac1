// The planar EKF behind the planar estimator interface.
#include "mcb/robots/planar/planar_ekf_estimator.h"

#include <algorithm>
#include <cmath>

#include <memory>
#include <string>

#include "mcb/robots/planar/mrclam_noise_fit.h"
#include "robots/planar/raw_planar_input.h"

namespace mcb {

namespace {

class PlanarEkfEstimator final : public PlanarEstimator {
 public:
  PlanarEkfEstimator(const PlanarEkfParams& params, const PlanarScenarioInfo& info)
      : ekf_(params, *info.beacons, info.camera_in_base) {
    ekf_.Init(info.init_pose);
  }

  StepStatus Step(const PlanarStepInput& in, Belief* out) override {
    std::string error;
    if (!input_.Read(in, &error)) return StepStatus::Error(error);
    if (has_prev_) ekf_.Predict(prev_, input_.step());
    const EkfUpdateReport u = ekf_.Update(input_.sightings(), input_.count(), input_.step().time_s);
    const Pose2 m = ekf_.mean();
    out->mean = {m.x_m, m.y_m, m.heading_rad};
    out->covariance = ekf_.covariance();
    out->measurements_used = u.used;
    out->measurements_rejected = u.rejected;
    if (u.nis_dof > 0) {
      out->nis = u.nis;
      out->nis_dof = u.nis_dof;
    }
    prev_ = input_.step();
    has_prev_ = true;
    return StepStatus::Ok();
  }

 private:
  PlanarEkf ekf_;
  RawPlanarInput input_;
  PlanarStep prev_;
  bool has_prev_ = false;
};

}  // namespace

PlanarEstimatorFactory MakePlanarEkfFactory(const PlanarEkfParams& params) {
  return [params](const PlanarScenarioInfo& info,
                  const EstimatorStreams&) -> MadeEstimator<PlanarEstimator> {
    if (info.beacons == nullptr) return {nullptr, "the planar EKF needs the beacon map"};
    PlanarEkfParams p = params;
    if (p.sensor.use_orientation && info.sightings == SightingKind::kRangeBearing)
      return {nullptr, "use_orientation needs full-pose sightings; this source gives range and "
                       "bearing only"};
    if (p.fitted_noise && info.fitted_noise != nullptr)
      ApplyMrclamNoiseFit(*info.fitted_noise, p.fitted_sensor_scale, p.fitted_motion_scale,
                          p.fitted_correlation, p.fitted_turn_noise, &p.sensor, &p.motion);
    p.sensor.correlation.model = p.correlation_model;
    if (p.heading_drift_state && p.fitted_noise && info.fitted_noise != nullptr) {
      // The slow part of the turn error (the simulator's model, mrclam_simulator.h) as a rate:
      // variance fraction q_w / window, scaled like the filter's odometry noise.
      const MrclamNoiseFit& fit = *info.fitted_noise;
      const OdometryCorrelation& oc = fit.odometry_correlation;
      p.drift_sigma_radps = std::sqrt(std::clamp(oc.turn_fraction, 0.0, 1.0) *
                                      fit.odometry.q_w_rad2ps * p.fitted_motion_scale /
                                      std::max(fit.odometry_window_s, 1e-9));
      p.drift_time_s = oc.turn_time_s;
    }
    if (p.camera_range_state && p.fitted_noise && info.fitted_noise != nullptr) {
      // The robot-to-robot spread of the fit robots' range calibration.
      const MrclamNoiseFit& fit = *info.fitted_noise;
      p.camera_offset_sigma_m = fit.range_offset_spread_m * p.camera_prior_scale;
      p.camera_scale_sigma = fit.range_scale_spread * p.camera_prior_scale;
      p.camera_range_centre_m = fit.range_centre_m;
    }
    if (p.odometry_state && p.fitted_noise && info.fitted_noise != nullptr) {
      const MrclamNoiseFit& fit = *info.fitted_noise;
      p.v_scale_sigma = fit.v_scale_spread * p.odometry_prior_scale;
      p.w_scale_sigma = fit.w_scale_spread * p.odometry_prior_scale;
      p.turn_per_m_sigma = fit.turn_per_m_spread * p.odometry_prior_scale;
    }
    return {std::make_unique<PlanarEkfEstimator>(p, info), ""};
  };
}

}  // namespace mcb
