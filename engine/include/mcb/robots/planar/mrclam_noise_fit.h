#pragma once
// The planar calibration for MRCLAM runs: the sighting and odometry noise of one or more robots'
// runs (mrclam_run.h) measured against their Vicon truth. This is what the built-in filters use
// on an MRCLAM scenario (filter field fitted_noise) and what its simulator draws from, fitted by
// default on the dataset's other robots (held out from the run being filtered).
//  - Sightings (landmarks with truth at their step): range error e_r = r_obs - r_truth, bearing
//    error e_b = wrap(b_obs - b_truth). Biases: medians. Range noise grows with range: sigma_r(r)
//    = range_sigma_per_m * max(r, 1 m), range_sigma_per_m = 1.4826 MAD of (e_r - bias) / max(r, 1)
//    (the Gaussian core; the heavy tail is the outlier fraction: |e_r - bias| > 3 sigma_r(r)).
//    Bearing noise is about constant over range: 1.4826 MAD of e_b - bias.
//  - Odometry, over windows of window_s with truth at both ends: forward displacement (along the
//    mean heading) and turn of the truth vs the integrated velocities, as the model of
//    planar_motion_model.h (VelocityOdometryNoise) by least squares, each fit repeated without
//    the windows beyond 5 robust sigmas (slips, Vicon glitches): forward = v_scale fwd_odo +
//    forward_per_rad |turn| (the distance not made good while turning: about -0.1 m/rad on
//    dataset 6, so that v_scale is about 1.03 where a scale alone is 0.93), then turn = w_scale
//    turn_odo + turn_per_m forward (the drift of unequal wheels: about -0.03 rad/m); noise per
//    unit time q = mean square of the inlying residuals / window_s.
#include <cstddef>
#include <string>
#include <vector>

#include "mcb/robots/planar/beacon_sensor_model.h"
#include "mcb/robots/planar/mrclam_reader.h"
#include "mcb/robots/planar/mrclam_run.h"
#include "mcb/robots/planar/planar_motion_model.h"
#include "mcb/robots/planar/planar_types.h"
#include "mcb/robots/planar/sighting_correlation.h"

namespace mcb {

// The slowly varying part of the velocity odometry's error: the correlation of the model's
// residuals (forward, turn) between windows dt apart on one run, fraction exp(-dt / time_s)
// (how much of a window's residual variance repeats; the drift and scale that change along a
// run). Measured for the simulator; the filters' noise per unit time does not use it.
struct OdometryCorrelation {
  double forward_fraction = 0.0;  // in [0, 1]
  double forward_time_s = 1.0;    // > 0
  double turn_fraction = 0.0;
  double turn_time_s = 1.0;
};

struct MrclamNoiseFit {
  std::vector<int> subjects;        // the robots fitted on
  std::size_t sightings = 0;        // landmark sightings with truth used
  std::size_t windows = 0;          // odometry windows used
  double range_bias_m = 0.0;
  double range_sigma_per_m = 0.03;  // sigma_r(r) = this * max(r, 1 m)
  double range_outlier_fraction = 0.0;
  double range_p90_abs_m = 0.0;     // 90th percentile of |e_r| (the tail, for reports)
  // How a camera's range calibration differs from robot to robot: on each fit robot's run the
  // inlying range errors (within 3 sigma_r of the pooled bias) by least squares as
  // e_r - range_bias_m = offset + scale (r - range_centre_m), r the true range, range_centre_m
  // the pooled mean range of the sightings; these are the sample standard deviations of the
  // runs' offset and scale (0 with fewer than two runs). The prior of the filters'
  // camera_range_state (planar_ekf.h).
  double range_centre_m = 0.0;
  double range_offset_spread_m = 0.0;
  double range_scale_spread = 0.0;
  double bearing_bias_rad = 0.0;
  double bearing_sigma_rad = 0.01;
  double bearing_outlier_fraction = 0.0;
  // Serial correlation of a landmark's sighting errors (sighting_correlation.h): of the range
  // errors over max(r, 1 m) and of the bearing errors, between sightings of the same landmark on
  // the same run.
  SightingCorrelation correlation;
  VelocityOdometryNoise odometry;
  // The turn noise split into a part per second and a part per radian turned: the inlying
  // squared turn residuals e^2 ~ q_w window_s + q_w_per_rad |w_scale sum(w dt)| by least squares
  // (both >= 0). On dataset 6 the residual of a 1 s window is about 0.017 rad driving straight
  // and 0.03-0.05 rad turning at 0.1-0.4 rad/s, on every robot. `odometry` keeps the pooled
  // q_w (q_w_per_rad 0); the filters use this split with fitted_turn_noise.
  VelocityOdometryNoise odometry_turn_split;
  OdometryCorrelation odometry_correlation;  // between odometry windows of one run
  // How the odometry model differs from robot to robot: the sample standard deviations of
  // v_scale, w_scale and turn_per_m fitted on each fit robot's run alone (0 with fewer than two
  // runs). The prior of the filters' odometry_state (planar_ekf.h).
  double v_scale_spread = 0.0;
  double w_scale_spread = 0.0;
  double turn_per_m_spread = 0.0;
  double odometry_window_s = 1.0;
  double odometry_delay_s = 0.0;  // FitMrclamOdometryDelay (or ...Response) on the same robots
  double odometry_time_constant_s = 0.0;  // FitMrclamOdometryResponse; 0: a pure delay
  double sighting_delay_s = 0.0;  // FitMrclamSightingDelay on the same robots
  std::string Describe() const;   // a multi-line human-readable report (mcbench calibrate)
};

// The odometry latency (mrclam_run.h, odometry_delay_s) that best lines the measured turn rate
// up with the Vicon's: on a 0.02 s grid of each recording's common span, the Vicon heading rate
// (central differences, 0.2 s moving average) against the odometry's w at t - delay scaled by
// least squares; the delay in [0, 0.5] s (0.01 s steps) with the smallest pooled mean square
// residual.
double FitMrclamOdometryDelay(const std::vector<const MrclamRecording*>& recordings);

// The base's response to its commanded velocities (mrclam_run.h: odometry_delay_s and
// odometry_time_constant_s): a delay and a first-order lag, fitted jointly as the delay alone
// above, except that the model (the lag's response to the delayed w) gets the same 0.2 s moving
// average as the Vicon rate, so that the lag is not fitted to the rate's own smoothing. Delay in
// [0, 0.5] s, time constant in [0, 0.3] s: a 0.02 s grid in both, then the 0.01 s neighbours of
// its best point. On dataset 6 about 0.1 s and 0.1-0.15 s, where the delay alone is 0.2 s.
struct MrclamOdometryResponse {
  double delay_s = 0.0;
  double time_constant_s = 0.0;
};
MrclamOdometryResponse FitMrclamOdometryResponse(
    const std::vector<const MrclamRecording*>& recordings);

// The camera latency (mrclam_run.h, sighting_delay_s): the delay in [0, 0.15] s (0.01 s steps)
// whose Vicon pose at t - delay predicts the landmark bearings best (pooled mean square of the
// bearing errors under 0.1 rad).
double FitMrclamSightingDelay(const std::vector<const MrclamRecording*>& recordings);

// What the built-in filters take from a fit (filter field fitted_noise): range sigma per metre
// of range (growing with range) and bias, bearing sigma (constant over range) and bias, the
// velocity odometry's scales and noise per unit time; no orientation term. For the particle
// filter also the robust floor of a sighting's log-likelihood, from the outlier fraction eps as a
// Gaussian + uniform mixture (Thrun Sec. 6.3) approximated by its larger term: the uniform's
// density over [0, max_range_m] relative to the Gaussian's peak at 3 m, log(eps / (1 - eps)
// sqrt(2 pi) sigma_r(3 m) / max_range_m), kept in [-12.5, -2].
// sensor_scale multiplies the fitted sensor sigmas, motion_scale the fitted odometry noise
// variances (the filters' fitted_sensor_scale / fitted_motion_scale fields: how much wider than
// the fitted Gaussian core a filter's model should be, chosen on held-out robots).
// use_correlation: the fit's sighting correlation (the filters' fitted_correlation), else none.
// turn_split: the odometry with its turn noise per second and per radian turned
// (odometry_turn_split; the filters' fitted_turn_noise), else per second only.
void ApplyMrclamNoiseFit(const MrclamNoiseFit& fit, double sensor_scale, double motion_scale,
                         bool use_correlation, bool turn_split, BeaconSensorParams* sensor,
                         MotionModelParams* motion);

// runs: MRCLAM runs (velocity odometry, range-bearing sightings) of `subjects`, with their truth.
// Fields stay at their defaults when a run set has too little data (< 20 sightings / windows).
MrclamNoiseFit FitMrclamNoise(const std::vector<const PlanarRun*>& runs,
                              const std::vector<int>& subjects, const BeaconMap& map,
                              double window_s = 1.0);

// The whole calibration of some robots' recordings, as an MRCLAM scenario's filters get it
// (mrclam_source_builder.h): both latencies fitted on them (unless `options` sets them, >= 0),
// their runs built with those latencies and `options`, and FitMrclamNoise on the runs. With
// options.odometry_time_constant_s < 0 the odometry's response (delay and lag) is fitted instead
// of its delay (FitMrclamOdometryResponse; a given odometry_delay_s >= 0 is kept).
// recordings: one per subject of `subjects`, of one dataset (the first one's landmark map).
MrclamNoiseFit CalibrateMrclam(const std::vector<const MrclamRecording*>& recordings,
                               const std::vector<int>& subjects, MrclamRunOptions options);

}  // namespace mcb
