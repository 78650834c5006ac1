#pragma once
// The posterior Cramer-Rao bound (stats/pcrlb.h) of the planar simulators' own models, along one
// simulated run: the expectations of Tichavsky et al. (1998) are taken at the run's true poses
// (the truth of a simulated planar run is the same recorded path in every trial) and over its
// actual sightings, so the bound is conditional on the measurement schedule (which beacons were
// seen at which step; the schedule itself is random, through the field of view, range limits and
// detection rate). It starts from the initial belief's information: every planar estimator is
// handed the true first pose (PlanarScenarioInfo::init_pose, planar_trial.h), so the bound starts
// at it exactly (J(0)^-1 = 0; the built-in filters' initial spread init.sigma is their own
// caution, not information they lack; a bound from a prior of that spread would be beaten by any
// filter that starts at the given pose). It uses no estimator parameter: every estimator of a
// scenario, plugins included, is held to the same bound.
//
// Motion (state x = [x_m, y_m, heading_rad], map frame): the pose moves by the true increment,
// which odometry reports with noise. ENMT482 (planar_simulator.h): the increment's (rot1, trans,
// rot2) (DecomposeOdometry, the rule the simulator and the filters share) seen with the noise
// variances of planar_noise_fit.h at the reported increment ((1 + bias) times the true one),
// divided by (1 + bias)^2 (an estimator that knows the bias divides it out);
// MRCLAM (mrclam_simulator.h): the displacement along the mean heading and the turn, with
// variances q_v dt and q_w dt. Linearised at the truth: F = J_(x (+) d)_x, Q = G Sigma G' with
// G = J_(x (+) d(u))_u; Q may be singular (a robot at rest: its odometry is exact).
//
// Sightings: H = J_z_x of each sighting at the true pose. ENMT482: range, bearing and beacon
// orientation from the camera (camera_in_base), sigmas sigma(r) at the true range; MRCLAM: range
// and bearing from the base, sigma_r = range_sigma_per_m max(r, 1 m), sigma_b. Outliers: Fisher
// information is convex in the density, so a mixture (1 - e) p + e q carries at most
// (1 - e) I(p) + e I(q). ENMT482's outliers add an independent uniform offset to the Gaussian
// error, which carries at most the Gaussian's information (the convolution inequality), so every
// sighting counts with 1/sigma^2; MRCLAM's are the Gaussian with 5 sigma: (1 - e + e / 25) / sigma^2.
// Left out (each makes the bound lower, i.e. still a bound): the information in the noise
// level's dependence on the state (2 (dsigma/dx)^2 / sigma^2, under 1% here).
//
// Events: a kidnap moves the truth in a way no model predicts; the bound ends there (NaN from
// the kidnap step on). An odometry jump is a fault the models do not have either; the bound
// ignores it. Cost: O(steps + sightings) 3x3 operations per trial, outside the estimator's time.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "mcb/robots/planar/mrclam_noise_fit.h"
#include "mcb/robots/planar/planar_noise_fit.h"
#include "mcb/robots/planar/planar_types.h"
#include "mcb/stats/pcrlb.h"

namespace mcb {

// (range, bearing, orientation) of the beacon at `beacon` (map frame) seen from the camera at
// `base` (+) camera_in_base, and J_z_x, its Jacobian with respect to the base pose.
Eigen::Vector3d CameraSighting(const Pose2& base, const Pose2& camera_in_base, const Pose2& beacon,
                               Eigen::Matrix3d* J_z_x);

// The bound along a simulated ENMT482 run (every step's reference is the truth); NaN from
// `end_step` on (the first kidnap; run.steps.size() for none).
std::vector<StepBound> PlanarSimulatorBound(const PlanarRun& run, const BeaconMap& beacons,
                                            const PlanarNoiseModel& model, const Pose2& camera_in_base,
                                            std::uint64_t end_step);

// The bound along a simulated MRCLAM run.
std::vector<StepBound> MrclamSimulatorBound(const PlanarRun& run, const BeaconMap& beacons,
                                            const MrclamNoiseFit& noise);

}  // namespace mcb
