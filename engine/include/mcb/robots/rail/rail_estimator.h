#pragma once
// The rail robot's estimator interface: what an estimator is given at creation (the fitted
// models) and per step (command and the six raw readings), and what it returns
// (estimator/belief.h: mean [x_m, v_mps, 0], covariance(0, 0) = Var[x], covariance(1, 1) =
// Var[v] or NaN when the speed is not estimated; the trace shows sqrt of both). The built-in EKF
// implements it, and so does every rail plugin (through engine/plugin/), so one trial loop
// (robots/rail/rail_trial.cpp) runs them all. Units: m, s, m/s; IR readings in volts.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "mcb/estimator/belief.h"
#include "mcb/robots/rail/rail_models.h"

namespace mcb {

inline constexpr int kRailReadingCount = 6;  // sonar1 sonar2 ir1 ir2 ir3 ir4 (RailSensor order)

struct RailStepInput {
  std::uint64_t index = 0;
  double time_s = 0.0;
  double dt_s = 0.0;             // 0 at step 0
  double v_cmd_mps = 0.0;
  double model_speed_mps = 0.0;  // the fitted motion model's speed: gain * v_cmd(t - lag)
  std::array<double, kRailReadingCount> readings{};  // raw; NaN when absent
};

struct RailScenarioInfo {
  const RailModels* models = nullptr;  // fitted sensor models and the motion model
  double init_x_m = 1.5;               // the prior of the first position...
  double init_sigma_m = 0.01;          // ...and its sigma
  // The rail's ends an estimator may assume are the motion model's wall_stop_m / far_stop_m
  // (fitted on the training run), never the span of this run's truth.
};

class RailEstimator {
 public:
  virtual ~RailEstimator() = default;
  virtual StepStatus Step(const RailStepInput& in, Belief* out) = 0;
};

// Makes the estimator of one trial (the built-in EKF: robots/rail/rail_ekf_estimator.h; plugins:
// engine/plugin/). Called once per trial, possibly from several threads at once.
using RailEstimatorFactory = std::function<MadeEstimator<RailEstimator>(
    const RailScenarioInfo&, const EstimatorStreams&)>;

// Makes the factory of one sweep point from its parameter values (see PlanarEstimatorMaker).
using RailEstimatorMaker = std::function<RailEstimatorFactory(std::vector<double> params)>;

}  // namespace mcb
