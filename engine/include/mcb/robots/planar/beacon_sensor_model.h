#pragma once
// Beacon sighting likelihood for the planar particle filter. A sighting is a beacon's pose in
// the camera frame (x forward, y left); the camera sits at camera_in_base on the robot. For each
// particle the beacon's map pose is brought into that particle's camera frame and compared with
// the sighting:
//   range:       Gaussian,  sigma_r = range_sigma_m * g(r)
//   bearing:     von Mises, log f = (cos(e_b) - 1) / sigma_b^2, sigma_b = bearing_sigma_rad g(r)
//   orientation: von Mises on the beacon's measured heading (optional), heading_sigma_rad g(r)
// with g(r) = max(r_obs, sigma_min_range_m) / 1 m when sigma_grows_with_range (variance about
// proportional to range^2, DESIGN.md), else 1. The von Mises form equals the Gaussian for small
// errors and needs no atan2 per particle. Each sighting's log-likelihood is floored at
// loglik_floor (robust to outliers and unknown data association errors), and a sighting that
// every particle explains only at the floor counts as rejected (it cannot change the weights).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "mcb/robots/planar/planar_particles.h"
#include "mcb/robots/planar/planar_types.h"
#include "mcb/robots/planar/sighting_correlation.h"

namespace mcb {

enum class SightingWeighting {
  kAll,      // every sighting of the step multiplies the weights (independent errors)
  kClosest,  // only the closest sighted beacon (the report's variant)
};

struct BeaconSensorParams {
  double range_sigma_m = 0.07;      // at 1 m (or at every range without growth)
  double bearing_sigma_rad = 0.05;
  double heading_sigma_rad = 0.3;   // beacon orientation term
  bool use_orientation = false;
  bool sigma_grows_with_range = true;
  double sigma_min_range_m = 1.0;   // g(r) = max(r, this) / 1 m
  double loglik_floor = -12.5;      // per sighting; <= 0
  double max_range_m = 8.0;         // sightings farther than this are rejected (gate)
  SightingWeighting weighting = SightingWeighting::kAll;
  // Calibration biases taken out of every sighting before weighing (fitted on MRCLAM: range
  // measured - predicted, bearing likewise): r_used = r_obs - range_bias_m, b_used = b_obs -
  // bearing_bias_rad.
  double range_bias_m = 0.0;
  double bearing_bias_rad = 0.0;
  bool bearing_grows_with_range = true;  // false: bearing_sigma_rad at every range
  // Set by the filters from the scenario (not a spec field): sightings carry range and bearing
  // only, so sensor resetting draws the heading (recovery.h, PoseFromRangeBearing).
  bool range_bearing_only = false;
  // Linear growth added to each sigma: sigma(r) = sigma g(r) + per_m r_obs. With
  // sigma_grows_with_range and bearing_grows_with_range false this is the fitted form
  // sigma(r) = a + b r of the simulator's noise model (planar_noise_fit.h). 0: off.
  double range_sigma_per_m = 0.0;
  double bearing_sigma_per_m = 0.0;
  double heading_sigma_per_m = 0.0;
  // Serial correlation of each landmark's sighting errors (sighting_correlation.h; fitted on
  // MRCLAM, off otherwise): the filters inflate a sighting's variances by the factors of a
  // SightingMemory.
  SightingCorrelation correlation;

  // The sigmas at observed range r_obs (the one rule for the PF, the EKF and recovery).
  double RangeSigma(double r_obs) const { return Grown(range_sigma_m, SigmaGrowth(r_obs), range_sigma_per_m, r_obs); }
  double BearingSigma(double r_obs) const {
    return Grown(bearing_sigma_rad, BearingGrowth(r_obs), bearing_sigma_per_m, r_obs);
  }
  double HeadingSigma(double r_obs) const {
    return Grown(heading_sigma_rad, SigmaGrowth(r_obs), heading_sigma_per_m, r_obs);
  }

  // Their squares.
  double RangeVariance(double r_obs) const {
    return GrownVariance(range_sigma_m, SigmaGrowth(r_obs), range_sigma_per_m, r_obs);
  }
  double BearingVariance(double r_obs) const {
    return GrownVariance(bearing_sigma_rad, BearingGrowth(r_obs), bearing_sigma_per_m, r_obs);
  }
  double HeadingVariance(double r_obs) const {
    return GrownVariance(heading_sigma_rad, SigmaGrowth(r_obs), heading_sigma_per_m, r_obs);
  }
  static double Grown(double sigma, double g, double per_m, double r_obs) { return sigma * g + per_m * r_obs; }
  // Without linear growth in the product form the filters have always used (so results without
  // it stay bit-identical).
  static double GrownVariance(double sigma, double g, double per_m, double r_obs) {
    if (per_m == 0.0) return sigma * sigma * g * g;
    const double s = Grown(sigma, g, per_m, r_obs);
    return s * s;
  }

  // g(r_obs) for the bearing sigma.
  double BearingGrowth(double r_obs) const {
    return bearing_grows_with_range ? SigmaGrowth(r_obs) : 1.0;
  }

  // g(r_obs): the factor on every sigma at observed range r_obs (see above).
  double SigmaGrowth(double r_obs) const {
    return sigma_grows_with_range ? std::max(r_obs, sigma_min_range_m) : 1.0;
  }
};

struct SightingCounts {
  int used = 0;
  int rejected = 0;  // unknown id, out of range, or explained by no particle above the floor
  int weighed = 0;   // sightings whose (floored) log-likelihood was added: used + floored ones
};

// Scratch columns reused every step.
struct SensorScratch {
  Eigen::ArrayXd step_loglik;
  void Resize(Eigen::Index n);
};

// Adds the log-likelihood of sightings[0..count) to particles.log_weight and leaves the sum over
// this step's sightings in scratch.step_loglik (0 when nothing was weighed). heading_cos/sin:
// cos and sin of the particles' headings (computed once per step by the caller). factors: one
// per sighting, on its range and bearing variances (sighting_correlation.h), or nullptr (none).
SightingCounts WeighSightings(const BeaconSensorParams& params, const BeaconMap& map,
                              const Pose2& camera_in_base, const BeaconSighting* sightings,
                              int count, const Eigen::ArrayXd& heading_cos,
                              const Eigen::ArrayXd& heading_sin, PlanarParticles& particles,
                              SensorScratch& scratch, const VarianceFactors* factors = nullptr);

// Range and bearing of a sighting in the camera frame.
inline double SightingRange(const BeaconSighting& s) { return std::hypot(s.x_m, s.y_m); }

// The mapped beacon a sighting is of, when the sighting is usable: a known id at a range in
// (0, max_range_m]; nullptr otherwise (the sighting is rejected).
inline const Beacon* UsableBeacon(const BeaconSensorParams& params, const BeaconMap& map,
                                  const BeaconSighting& s) {
  const double r = SightingRange(s);
  return r > 1e-6 && r <= params.max_range_m ? map.Find(s.id) : nullptr;
}

// weighting kClosest: the index of the closest usable sighting of sightings[0..count), -1 when
// none is usable.
int ClosestUsableSighting(const BeaconSensorParams& params, const BeaconMap& map,
                          const BeaconSighting* sightings, int count);

}  // namespace mcb
