#pragma once
// Noise models of the planar robot, fitted from a recorded run against its cleaned SLAM
// reference, for the simulator and for reports.
//
// Odometry (Thrun, Burgard, Fox, Probabilistic Robotics, 5.4, rot1-trans-rot2): each step's true
// increment (rot1, trans, rot2) is seen by odometry as
//   rot1' = (1 + rotation_bias) rot1 + N(0, alpha1 rot1^2 + alpha2 trans^2)
//   trans' = (1 + translation_bias) trans + N(0, alpha3 trans^2 + alpha4 (rot1^2 + rot2^2))
//   rot2' = (1 + rotation_bias) rot2 + N(0, alpha1 rot2^2 + alpha2 trans^2)
// (alphas are variances per squared motion, as in Thrun's Table 5.6). The fit compares odometry
// and reference increments over windows of `window_steps` steps (so that the reference's own
// per-step jitter is small against the motion), regressing squared errors on the per-step
// squared motions summed over the window plus a constant, which absorbs the reference's noise
// (reported as reference_*_sigma).
//
// Beacon sightings: bearing limits (field of view) and range limits are the observed extremes;
// the detection rate is the fraction of (step, beacon) pairs inside those limits that were seen,
// per range bin; errors (observed - predicted through the camera offset) have
// sigma(r) = a + b r for range, bearing and orientation (fitted to |e| sqrt(pi/2) by least
// squares after rejecting errors beyond `outlier_sigmas` sigmas, iterated), plus a range bias
// and the outlier rate.
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "mcb/robots/planar/odometry_increment.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

struct LinearSigma {  // sigma(r) = a + b r, clamped at >= 1e-6
  double a = 0.0, b = 0.0;
  double At(double r_m) const { return std::max(1e-6, a + b * r_m); }
};

struct PlanarNoiseModel {
  // Odometry.
  double alpha1 = 0.0, alpha2 = 0.0, alpha3 = 0.0, alpha4 = 0.0;  // rad^2/rad^2, rad^2/m^2, ...
  double translation_bias = 0.0, rotation_bias = 0.0;             // fractional scale errors
  // Camera / beacon detection.
  double bearing_min_rad = -0.5, bearing_max_rad = 0.5;
  double range_min_m = 0.3, range_max_m = 4.0;
  std::vector<double> detection_bin_edges_m;  // ascending, size = detection_rate.size() + 1
  std::vector<double> detection_rate;         // per bin, in [0, 1]
  double range_bias_m = 0.0;
  LinearSigma range_sigma{0.02, 0.02};
  LinearSigma bearing_sigma{0.01, 0.01};
  LinearSigma orientation_sigma{0.05, 0.02};
  double outlier_rate = 0.0;       // fraction of sightings far outside the Gaussian
  double outlier_range_m = 0.5;    // outliers: extra uniform range error in [-x, x]
  double outlier_bearing_rad = 0.2;

  // The detection probability at range r (0 outside the range limits).
  double DetectionRate(double r_m) const;
};

struct PlanarNoiseFitOptions {
  int window_steps = 10;
  double detection_bin_m = 0.5;
  double outlier_sigmas = 4.0;
};

struct PlanarNoiseFit {
  PlanarNoiseModel model;
  // Odometry fit diagnostics.
  std::size_t odometry_windows = 0;
  double reference_position_sigma_m = 0.0;  // reference jitter implied by the regression constant
  double reference_heading_sigma_rad = 0.0;
  double odometry_trans_rms_m = 0.0;    // per window, after removing bias
  double odometry_heading_rms_rad = 0.0;
  // Sensor fit diagnostics.
  std::size_t sightings_used = 0;
  std::size_t candidates = 0;           // (step, beacon) pairs inside the limits
  std::size_t outliers = 0;
  std::string Describe() const;         // a multi-line human-readable report
};

// Fits the model. `run` must be prepared (odometry in the map frame, reference cleaned);
// only steps with a valid reference (and windows of them) are used.
PlanarNoiseFit FitPlanarNoise(const PlanarRun& run, const BeaconMap& map, const Pose2& camera_in_base,
                              const PlanarNoiseFitOptions& options = {});

// Odometry increments (rot1, trans, rot2) of the fit: DecomposeOdometry of each reading, the
// filters' decomposition (robots/planar/odometry_increment.h).

}  // namespace mcb
