#pragma once
// The rail robot's fitted models: the motion model (measured vs commanded speed) and one
// sensor model per range sensor. Written by `mcbench calibrate -o` (robots/rail/rail_models_json.h).
//
// Motion (position-only state x, m): x_{k+1} = x_k + dt_k s_k + w_k, Var[w_k] = q dt_k, where the
// modelled speed s_k over [t_k, t_{k+1}] is
//   kFitted:  s_k = gain * u(t_k - lag_s)                       (gain = slip, lag = response)
//   kReport:  s_k = (0.77 + 0.005 t_i) u_k for u_k > 0, (0.77 - 0.005 t_i) u_k for u_k < 0,
//             0 for u_k = 0, t_i += 0.01 while u_k == u_{k-1}, else t_i = 0 (report Eq. 3)
//   kCommand: s_k = u_k                                          (dead reckoning on commands)
// q is fitted per kind from the training run's drift at `horizon_s` (robots/rail/calib/rail_motion_fit.h).
// Drift model of the two-state filter and of the simulator: the true speed is s_k + c_k g_k and
// the position gets white noise of variance (q_white + q_white_per_m |s_k|) dt_k, where g is a
// Gauss-Markov process (tau, sigma) and c_k its scale:
//   speed-proportional (gm_sigma_rel > 0, what calibrate fits): c_k = s_k, g the relative speed
//     error with stationary sigma gm_sigma_rel. The error grows with the distance driven, not
//     with time (Chong and Kleeman, "Accurate odometry and error modelling for a mobile robot",
//     ICRA 1997: wheel-displacement variance proportional to the distance): a model fitted on
//     a slow run then holds on a fast one, and a stopped robot does not drift.
//   absolute (gm_sigma_rel = 0, models files written before it): c_k = 1, g the speed error in
//     m/s with sigma gm_sigma_mps, whatever the speed.
#include <array>
#include <string>
#include <vector>

#include "mcb/robots/rail/rail_sensor_model.h"

namespace mcb {

enum class RailMotionKind { kFitted, kReport, kCommand };

// The drift model a RailMotionModel was fitted with (robots/rail/calib/rail_motion_fit.h):
//   kAbsolute:     speed error Gauss-Markov in m/s plus white noise per second;
//   kPerMetre:     the same plus white noise per metre driven (Chong and Kleeman 1997; the
//                  default);
//   kProportional: relative speed error (speed-proportional) plus white noise per second and
//                  per metre driven.
enum class RailDrift { kAbsolute, kPerMetre, kProportional };
// Its name as in specs and models files: "absolute", "per_metre", "proportional".
const char* RailDriftName(RailDrift drift);

struct RailMotionModel {
  RailMotionKind kind = RailMotionKind::kFitted;
  double gain = 1.0;
  double lag_s = 0.0;
  // The lag of least squared residual; lag_s is the smallest lag that fits as well
  // (robots/rail/calib/smallest_adequate.h). Reported by calibrate, not used by the filter.
  double best_fit_lag_s = 0.0;
  double q_m2_per_s = 1e-4;        // random-walk process noise density for the filter
  double horizon_s = 0.5;          // the drift horizon q was fitted at
  double residual_rms_mps = 0.0;   // RMS of measured - modelled speed (report)
  // The drift model above (filter's two-state form and simulator).
  double gm_tau_s = 5.0, gm_sigma_mps = 0.0, q_white_m2_per_s = 0.0;
  double gm_sigma_rel = 0.0;       // > 0: speed-proportional drift (gm_sigma_mps unused)
  double q_white_m2_per_m = 0.0;   // white position variance per metre driven
  // The drift model the fields above were fitted with (a models file written before this field
  // existed: inferred from them, see RailModelsFromJson).
  RailDrift drift = RailDrift::kAbsolute;
  // The wall stop: the closest the robot came to the wall in the training run (its bumper
  // touches the stop there; commands cannot push it closer).
  double wall_stop_m = 0.0;
  // The far end: the farthest the robot went in the training run plus 0.25 m (a generous
  // bound; the belief is kept inside [wall_stop_m, far_stop_m]).
  double far_stop_m = 5.0;
  // Speed-error variance added at a command change du: (step_sigma_per_mps * du)^2 (m/s)^2.
  // The robot's response to a step is not linear in u (overshoot, stiction): fitted from the
  // mean speed residual over the half second after each change.
  double step_sigma_per_mps = 0.0;
};

// c_k of the drift model above: s for speed-proportional drift, 1 for absolute.
inline double DriftScale(const RailMotionModel& m, double speed_mps) {
  return m.gm_sigma_rel > 0.0 ? speed_mps : 1.0;
}
// The stationary sigma of g.
inline double DriftSigma(const RailMotionModel& m) {
  return m.gm_sigma_rel > 0.0 ? m.gm_sigma_rel : m.gm_sigma_mps;
}

// The modelled speed s_k for every interval [t_k, t_{k+1}] of a command profile (the last
// entry repeats the one before). Preconditions: time_s increasing, same size as command_mps.
std::vector<double> ModelledSpeeds(const RailMotionModel& model, const std::vector<double>& time_s,
                                   const std::vector<double>& command_mps);

struct RailModels {
  std::array<RailSensorModel, kRailSensorCount> sensors;
  RailMotionModel motion;
  std::string calibration_file, motion_file;  // what they were fitted from (report)
  std::string options;                        // fit options, e.g. "irls|lm"
};

}  // namespace mcb
