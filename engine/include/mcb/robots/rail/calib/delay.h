#pragma once
// Sensor delay detection by a fit over lags: for each candidate delay d on a grid, the robust
// misfit (median standardised residual) of z(t) against h(x(t - d)) (truth interpolated
// linearly), the d that minimises it, and then the smallest d whose clipped residuals are not
// significantly worse (robots/rail/calib/smallest_adequate.h): a delay the run cannot tell from a smaller
// one is not trusted.
// Needs a run where the robot moves fast enough that a delay shows (training1, not the slow
// calibration run: at 0.02 m/s a 0.4 s delay is 8 mm).
#include <vector>

#include "mcb/robots/rail/rail_sensor_model.h"

namespace mcb {

struct DelayEstimate {
  double delay_s = 0.0;           // the smallest delay that fits as well as best_fit_delay_s
  double best_fit_delay_s = 0.0;  // the delay of least misfit
  double misfit_at_zero = 0.0;  // median |r| / sigma at d = 0
  double misfit = 0.0;          // at best_fit_delay_s
  int samples = 0;
};

// Position at time t by linear interpolation of (time_s, x_m) (clamped at the ends).
double InterpolateAt(const std::vector<double>& time_s, const std::vector<double>& x_m, double t);

// model: its h and sigma are used, its delay ignored. Grid 0..max_delay_s by step_s.
DelayEstimate EstimateDelay(const RailSensorModel& model, const std::vector<double>& time_s,
                            const std::vector<double>& truth_m, const std::vector<double>& z,
                            double max_delay_s = 1.0, double step_s = 0.01);

}  // namespace mcb
