#pragma once
// Fits the rail motion model (robots/rail/rail_models.h) from a run with truth: measured speed vs
// commanded speed. Gain and lag (kFitted) by least squares over a grid of lags; process noise
// q from the drift of the position residual over `horizon_s`; the drift model of the two-state
// filter and the simulator (RailDrift below, rail_models.h) from the drift curve over horizons
// 1..64 steps.
#include "mcb/core/input_error.h"
#include "mcb/robots/rail/rail_log.h"
#include "mcb/robots/rail/rail_models.h"

namespace mcb {

// The drift model fitted for the two-state filter and the simulator: RailDrift (rail_models.h).
// The default is kPerMetre, chosen on the held-out splits of README "Rail" (lower RMSE than
// kAbsolute on all five, and the better worst-split consistency).
struct RailMotionFitOptions {
  RailDrift drift = RailDrift::kPerMetre;
  RailMotionKind kind = RailMotionKind::kFitted;
  // The filter integrates the model between corrections over about this long; q is the
  // residual drift variance at this horizon divided by it (white-noise q under-states a
  // correlated error by the ratio Var[drift(T)] / (T q_1step), about 2.5 at 0.5 s on training1).
  double horizon_s = 0.5;
  double max_lag_s = 0.6;
};

// Fails (naming the file) when the log has no truth.
Expected<RailMotionModel> FitRailMotion(const RailLog& log, const RailMotionFitOptions& options);

// Var of the n-step sum of r (r: per-step position residuals), for n >= 1.
double DriftVariance(const std::vector<double>& r, int n);

}  // namespace mcb
