#pragma once
// The particle filter (robots/planar/particle_filter.h) as a PlanarEstimator. Per trial: the filter
// is made from the scenario (beacons, camera offset, free space of the grid or of the beacons'
// bounds grown by params.init.margin_m) and initialised from the kInit stream (around
// PlanarScenarioInfo::init_pose with params.init.sigma, or globally); every later draw comes
// from the kFilter stream. Per step: Predict from the previous step (not at step 0), Update,
// then the belief is the weighted mean and covariance of the set, with the update's counts,
// ESS, resampled/recovered flags and the particle count. With params.sensors using the laser,
// the step's laser scan (PlanarStepInput::laser_ranges, when there is one) is weighed in
// `laser_field` (likelihood_field.h), shared by every trial of the factory.
#include <memory>

#include "mcb/robots/planar/planar_estimator.h"
#include "mcb/robots/planar/particle_filter.h"

namespace mcb {

PlanarEstimatorFactory MakeParticleFilterFactory(
    const ParticleFilterParams& params, std::shared_ptr<const LikelihoodField> laser_field = nullptr);

}  // namespace mcb
