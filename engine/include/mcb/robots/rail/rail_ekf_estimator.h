#pragma once
// The rail EKF (robots/rail/rail_ekf.h) as a RailEstimator, configured by a RailFilterConfig
// (robots/rail/rail_trial.h). What it needs of the run's command profile is computed once in the
// factory (the profile is part of the scenario, known before the run): the speeds of the
// filter's motion model s_k and, per selected sensor with delay compensation, the offsets
// D_k - D(t_k - delay) of the cumulative modelled displacement D.
//
// Per trial: the belief starts at RailScenarioInfo::init_x_m with variance init_sigma_m^2 (and
// Var[e] = sigma_e^2 with the velocity state). Per step k: predict with s_{k-1} over dt (not at
// step 0), widen on a command step, update with each selected sensor's reading in the
// configured order (sequentially or by BLUE fusion), then lock-out recovery. The belief is
// mean [x, s_k + e, 0], covariance [P00 P01; P01 P11] (P11 NaN without the velocity state).
// Steps must come in order, with in.index < the profile's length.
#include <memory>

#include "mcb/robots/rail/rail_estimator.h"
#include "mcb/robots/rail/rail_log.h"
#include "mcb/robots/rail/rail_trial.h"

namespace mcb {

RailEstimatorFactory MakeRailEkfFactory(const RailFilterConfig& config,
                                        std::shared_ptr<const RailModels> models,
                                        std::shared_ptr<const RailLog> profile);

}  // namespace mcb
