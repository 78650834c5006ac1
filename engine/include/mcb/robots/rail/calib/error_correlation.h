#pragma once
// A rail sensor's error correlation over position. A range sensor's error is partly the
// calibration curve's misfit at that position (the wall's texture, the beam's footprint), so two
// readings taken a few millimetres apart share part of their error: a filter that treats them as
// independent averages a bias away that stays, and its sigma shrinks too fast where the robot
// moves slowly. Model: the correlation of the standardised errors (z - h(x)) / sigma(x) of two
// inlier readings |dx| apart is c exp(-|dx| / L) (a Gauss-Markov process in position; at rest,
// dx = 0, the readings repeat the error, which is hold_at_rest's rule). Fitted on the
// calibration run from the pairs of inlier readings up to `max_lag` samples apart that moved at
// least `min_dx_m` (the standstills' repeats are left to hold_at_rest), binned by |dx| on a
// log scale; L on a log grid, c by weighted least squares given L (weights: pairs per bin).
//
// The filter's use (RailFilterConfig::sensor_correlation): a reading dx from the sensor's last
// used one carries the information of 1 / (1 + 2 c r / (1 - r)) independent readings,
// r = exp(-|dx| / L) (the variance of the mean of readings spaced dx apart with correlation
// c r^j at lag j is (sigma^2 / n)(1 + 2 c r / (1 - r))), so its variance is scaled up by that.
#include <vector>

#include "mcb/robots/rail/rail_sensor_model.h"

namespace mcb {

struct ErrorCorrelationOptions {
  int max_lag = 60;          // samples
  double min_dx_m = 1e-3;
  double max_dx_m = 0.5;
};

struct ErrorCorrelation {
  double fraction = 0.0;   // c, in [0, 0.95]
  double length_m = 0.0;   // L (0: not fitted)
  int pairs = 0;
};

// x_m: the true positions the readings z reflect (already delayed by the sensor's delay).
ErrorCorrelation FitErrorCorrelation(const RailSensorModel& model, const std::vector<double>& x_m,
                                     const std::vector<double>& z,
                                     const ErrorCorrelationOptions& options = {});

// The variance factor above for a reading |dx| from the last used one (1 when c or L is 0).
double CorrelatedReadingVarianceScale(double fraction, double length_m, double dx_m);

}  // namespace mcb
