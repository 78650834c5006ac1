#pragma once
// The MRCLAM half of the planar scenario builder: {"robot": "planar", "source": {"type":
// "recorded" | "simulated", "format": "mrclam", "dataset": DIR, "subject": N, ...}} -> a
// PlanarSource. Fields (every one validated; errors name the field):
//   dataset            MRCLAM dataset directory under the data root (required)
//   subject            the robot, 1..5, with its three RobotN_*.dat files (required)
//   fit_subjects       robots the filters' noise is fitted on (default: the dataset's other
//                      robots, so the run is held out; the subject itself when it is alone)
//   correlation_subjects  robots the sightings' serial correlation is fitted on instead (e.g.
//                      [subject]: its own sightings against its own Vicon truth; default:
//                      fit_subjects). Measured, not better held out (README, "MRCLAM runs")
//   sensor_fit_subjects   robots the whole sighting model is fitted on instead (range and
//                      bearing bias, sigma and tail, the correlation, the camera latency; the
//                      odometry and its latency stay fit_subjects'; default: fit_subjects)
//   sim_fit_subjects   simulated: robots the simulator's noise is fitted on (default [subject])
//   truth_max_gap_s    longest Vicon gap interpolated across (default 0.5 s; mrclam_run.h)
//   odometry_delay_s   the odometry's latency (default: fitted on fit_subjects,
//                      FitMrclamOdometryDelay; about 0.2 s on dataset 6)
//   odometry_response  how the base follows its commanded velocities (the odometry rows):
//                      "delay" (default: the command itself, delayed) or "first_order" (a
//                      delay and a first-order lag fitted together, FitMrclamOdometryResponse)
//   odometry_time_constant_s  first_order: the lag's time constant (default: fitted)
//   sighting_delay_s   the camera's latency (default: fitted on fit_subjects,
//                      FitMrclamSightingDelay)
//   keep_robot_sightings  pass sightings of other robots on (default false: left out)
//   start_s, duration_s   the part of the run used (default: all of it), from its first step
//   sensor_noise_scale, odometry_noise_scale   simulated: factors on the simulator's sigmas
//   sighting_correlation  simulated: draw each landmark's sighting errors with the fitted serial
//                      correlation (default true; false: independent, mrclam_simulator.h)
//   odometry_correlation  simulated: draw the odometry's error with its fitted slowly varying
//                      part (default true; false: white noise per unit time only)
// "events" are not supported on MRCLAM sources.
#include <memory>
#include <nlohmann/json.hpp>

#include "mcb/robots/planar/planar_source.h"
#include "runner/point_builder.h"

namespace mcb {

// True when the scenario's source names "format": "mrclam".
bool IsMrclamScenario(const nlohmann::json& scenario);

Expected<std::shared_ptr<const PlanarSource>> BuildMrclamSource(const nlohmann::json& scenario,
                                                                const BuildContext& ctx);

}  // namespace mcb
