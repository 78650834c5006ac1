#pragma once
// The planar EKF (robots/planar/planar_ekf.h) as a PlanarEstimator. Per trial: initialised at
// PlanarScenarioInfo::init_pose with params.init_sigma (no random draws). Per step: Predict
// from the previous step (not at step 0), Update, then the belief is the mean and P, with the
// update's counts and its NIS (when a sighting was accepted).
#include "mcb/robots/planar/planar_estimator.h"
#include "mcb/robots/planar/planar_ekf.h"

namespace mcb {

PlanarEstimatorFactory MakePlanarEkfFactory(const PlanarEkfParams& params);

}  // namespace mcb
