// The particle filter behind the planar estimator interface.
#include "mcb/robots/planar/planar_pf_estimator.h"

#include <memory>
#include <string>

#include "mcb/robots/planar/mrclam_noise_fit.h"
#include "robots/planar/raw_planar_input.h"

namespace mcb {

namespace {

class ParticleFilterEstimator final : public PlanarEstimator {
 public:
  ParticleFilterEstimator(const ParticleFilterParams& params, const PlanarScenarioInfo& info,
                          const EstimatorStreams& streams, const LikelihoodField* laser_field)
      : pf_(params, *info.beacons, info.camera_in_base,
            MakeFreeSpace(info.grid, *info.beacons, params.init.margin_m), laser_field),
        rng_(streams.filter) {
    scan_.angles_rad = info.laser_angles_rad;
    scan_.max_range_m = info.laser_max_range_m;
    if (params.init.type == InitType::kGlobal) {
      pf_.InitGlobal(*streams.init);
    } else {
      pf_.InitAroundPose(info.init_pose, *streams.init);
    }
  }

  StepStatus Step(const PlanarStepInput& in, Belief* out) override {
    std::string error;
    if (!input_.Read(in, &error)) return StepStatus::Error(error);
    if (has_prev_) pf_.Predict(prev_, input_.step(), *rng_);
    scan_.ranges = in.laser_ranges;
    const UpdateReport u = pf_.Update(input_.sightings(), input_.count(), *rng_, input_.step().time_s,
                                      in.laser_ranges != nullptr ? &scan_ : nullptr);
    const PoseBelief b = pf_.Estimate();
    out->mean = {b.mean.x_m, b.mean.y_m, b.mean.heading_rad};
    out->covariance = b.covariance;
    out->measurements_used = u.sightings.used;
    out->measurements_rejected = u.sightings.rejected;
    out->ess = u.ess;
    out->particles = static_cast<std::int64_t>(pf_.particles().size());
    out->resampled = u.resampled;
    out->recovered = u.recovered;
    prev_ = input_.step();
    has_prev_ = true;
    return StepStatus::Ok();
  }

 private:
  PlanarParticleFilter pf_;
  Rng* rng_;
  RawPlanarInput input_;
  LaserScanView scan_;
  PlanarStep prev_;
  bool has_prev_ = false;
};

}  // namespace

PlanarEstimatorFactory MakeParticleFilterFactory(const ParticleFilterParams& params,
                                                 std::shared_ptr<const LikelihoodField> laser_field) {
  return [params, laser_field](const PlanarScenarioInfo& info,
                               const EstimatorStreams& streams) -> MadeEstimator<PlanarEstimator> {
    if (info.beacons == nullptr || streams.filter == nullptr || streams.init == nullptr)
      return {nullptr, "the particle filter needs the beacon map and both random streams"};
    if (params.sensors != PlanarSensors::kBeacons &&
        (laser_field == nullptr || info.laser_angles_rad.empty()))
      return {nullptr, "the particle filter weighs laser scans: it needs the likelihood field and "
                       "a source with a laser"};
    ParticleFilterParams p = params;
    p.sensor.range_bearing_only = info.sightings == SightingKind::kRangeBearing;
    if (p.sensor.use_orientation && p.sensor.range_bearing_only)
      return {nullptr, "use_orientation needs full-pose sightings; this source gives range and "
                       "bearing only"};
    if (p.fitted_noise && info.fitted_noise != nullptr)
      ApplyMrclamNoiseFit(*info.fitted_noise, p.fitted_sensor_scale, p.fitted_motion_scale,
                          p.fitted_correlation, p.fitted_turn_noise, &p.sensor, &p.motion);
    p.sensor.correlation.model = p.correlation_model;
    if (p.camera_range_state && p.fitted_noise && info.fitted_noise != nullptr) {
      // The robot-to-robot spread of the fit robots' range calibration.
      const MrclamNoiseFit& fit = *info.fitted_noise;
      p.camera = {fit.range_offset_spread_m * p.camera_prior_scale,
                  fit.range_scale_spread * p.camera_prior_scale, fit.range_centre_m,
                  p.camera_time_s};
    }
    return {std::make_unique<ParticleFilterEstimator>(p, info, streams, laser_field.get()), ""};
  };
}

}  // namespace mcb
