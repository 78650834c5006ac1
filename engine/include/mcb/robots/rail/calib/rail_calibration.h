#pragma once
// `mcbench calibrate`: fits every rail sensor model from a calibration run (truth `range`) and
// the motion model from a training run, detects sensor delays on the training run, and writes a
// readable report.
//
// Per sensor: h(x) (sonar2 linear; sonar1 linear or cubic, whichever predicts the training run
// better; IR k1/(k2+x)+k3+k4 x by LM, fitted over the datasheet range), sigma(x) = s0 + s1 x
// from the inliers, the outlier rate, the usable range (the longest stretch of the fitted range
// where h is monotonic and the position-equivalent noise sigma / |h'| <= max_equiv_sigma_m),
// and the delay (then h is refitted against the delayed truth).
#include <string>

#include "mcb/robots/rail/calib/rail_motion_fit.h"
#include "mcb/robots/rail/calib/robust_fit.h"
#include "mcb/core/input_error.h"
#include "mcb/robots/rail/rail_log.h"
#include "mcb/robots/rail/rail_models.h"

namespace mcb {

struct RailCalibrationOptions {
  RobustFitOptions fit;             // outlier rule and fit method
  RailMotionFitOptions motion;
  bool detect_delays = true;
  double max_delay_s = 1.0;
  double max_equiv_sigma_m = 0.25;  // usable range: sigma(x) / |h'(x)| at most this
};

// One sensor from (x, z) pairs; `delay_s` is stored and `x_m` must already be delayed.
RailSensorModel FitRailSensor(RailSensor sensor, const std::vector<double>& x_m,
                              const std::vector<double>& z, int poly_degree,
                              const RailCalibrationOptions& options);

// Both logs need truth (else an InputError naming the file).
Expected<RailModels> CalibrateRail(const RailLog& calibration, const RailLog& motion,
                                   const RailCalibrationOptions& options);

// A human-readable multi-line report of the fitted models.
std::string RailCalibrationReport(const RailModels& models);

}  // namespace mcb
