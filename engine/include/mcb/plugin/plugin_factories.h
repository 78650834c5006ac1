#pragma once
// Adapters from a plugin estimator (plugin/plugin_estimator.h) to the engine's estimator
// interfaces (estimator/planar_estimator.h, estimator/rail_estimator.h), as factories the
// robots' trial loops call once per trial.
//
// A factory copies `param_values` (table order; enum = index, bool = 0 / 1) and, per call,
// builds the ABI's scenario from the scenario info, wraps the trial's streams as mcb_rng and
// calls the plugin's create(); the estimator it returns calls step() per step and destroy() on
// destruction. Planar: beacons (and the occupancy grid as a 0/1 free-cell array) are converted
// once per factory and shared by its estimators; the factory may be called from many threads.
// Rail: the rail's ends given to the plugin (wall_x_m, end_x_m) are the motion model's
// wall_stop_m and far_stop_m, as the built-in EKF bounds its belief; the sensors' summaries and
// the motion gain / lag / q come from RailScenarioInfo::models (which must not be null).
// The streams (EstimatorStreams) and the scenario info's pointees must outlive the estimator.
// The grid is given in its own frame: when it is placed in the map frame (grid_in_map) only a
// translation can be expressed, so a rotated grid's free cells are given as null (no map).
//
// Failures fail the trial, never the process: a create() error or a wrong number of parameter
// values -> MadeEstimator::error, a step() error -> StepStatus::Error, each prefixed by the type
// name ("planar-ukf: create: ...", "planar-ukf: step 12: ..."); a C++ exception thrown out of
// the plugin is caught ("... threw an exception across the C ABI"). The belief is returned as the
// plugin wrote it (NaN included: the trial loop rejects non-finite beliefs); the host pre-fills
// it with NaN mean and covariance and "not reported" diagnostics.
#include <functional>
#include <memory>
#include <vector>

#include "mcb/robots/planar/planar_estimator.h"
#include "mcb/robots/rail/rail_estimator.h"
#include "mcb/plugin/plugin_estimator.h"

namespace mcb {

using PluginPlanarFactory = std::function<MadeEstimator<PlanarEstimator>(
    const PlanarScenarioInfo&, const EstimatorStreams&)>;
using PluginRailFactory =
    std::function<MadeEstimator<RailEstimator>(const RailScenarioInfo&, const EstimatorStreams&)>;

// Preconditions: estimator is a planar (rail) plugin estimator.
PluginPlanarFactory MakePluginPlanarFactory(std::shared_ptr<const PluginEstimator> estimator,
                                            std::vector<double> param_values);
PluginRailFactory MakePluginRailFactory(std::shared_ptr<const PluginEstimator> estimator,
                                        std::vector<double> param_values);

}  // namespace mcb
