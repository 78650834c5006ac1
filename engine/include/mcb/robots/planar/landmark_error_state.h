#pragma once
// The particle filter's state for serially correlated sighting errors
// (SightingCorrelation::AsState(), sighting_correlation.h): each landmark's range and bearing
// error is e = sigma(r) (sqrt(f) c + sqrt(1 - f) w), w white and c a unit-variance AR(1)
// (first-order Gauss-Markov) process, c(t + dt) = q c(t) + sqrt(1 - q^2) n, q = exp(-dt / T),
// with f and T the fit's fraction and time constant. Given a particle's pose the sighting is
// linear and Gaussian in c, so c is Rao-Blackwellised (Doucet, de Freitas, Murphy & Russell,
// "Rao-Blackwellised particle filtering for dynamic Bayesian networks", UAI 2000): every
// particle carries the mean of each landmark's c and all particles share its variance (the
// Kalman variance recursion does not depend on the pose: H = sigma sqrt(f) and R = sigma^2 (1 -
// f) are functions of the observed range only). A particle's weight is its innovation's
// likelihood N(nu; 0, H^2 P + R) (floored as in beacon_sensor_model.h), then its mean takes the
// scalar Kalman update. A landmark's state is decayed lazily to each of its sightings (exact for
// the AR(1)); a landmark never seen has mean 0 and variance 1. Means follow their particles
// through resampling (Gather). The bearing innovation is the wrapped angle error (a Gaussian,
// not the von Mises form of the independent model; the two agree at the sighting's small errors).
#include <Eigen/Core>
#include <vector>

#include "mcb/robots/planar/beacon_sensor_model.h"
#include "mcb/robots/planar/planar_particles.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

class LandmarkErrorState {
 public:
  // As WeighSightings (beacon_sensor_model.h), with each sighting's correlated error as state:
  // adds the floored log-likelihoods to particles.log_weight (the step's sum in
  // scratch.step_loglik) and updates the sighted landmarks' error means and variances. A
  // particle for which a sighting falls below the floor (an outlier to it) keeps its mean.
  SightingCounts Weigh(const BeaconSensorParams& params, const BeaconMap& map,
                       const Pose2& camera_in_base, const BeaconSighting* sightings, int count,
                       double time_s, const Eigen::ArrayXd& heading_cos,
                       const Eigen::ArrayXd& heading_sin, PlanarParticles& particles,
                       SensorScratch& scratch);

  // After resampling: particle k takes the error means of particle ancestors[k].
  void Gather(const std::vector<int>& ancestors);

  // Shared variance of landmark id's range (bearing) error state at its last sighting (1 when
  // never sighted); for tests.
  double RangeVariance(int id) const;
  double BearingVariance(int id) const;
  // A particle's mean of landmark id's range error state at its last sighting (0 when never
  // sighted); for tests.
  double RangeMean(int id, Eigen::Index particle) const;

 private:
  struct Landmark {
    int id = 0;
    double time_s = 0.0;  // of its last sighting
    double var_range = 1.0, var_bearing = 1.0;
    Eigen::ArrayXd mean_range, mean_bearing;  // one per particle
  };
  Landmark& Prepare(const SightingCorrelation& c, int id, double time_s, Eigen::Index n);
  const Landmark* Find(int id) const;

  std::vector<Landmark> landmarks_;
  Eigen::ArrayXd gather_scratch_;
};

}  // namespace mcb
