#pragma once
// Recovery from a lost particle set (filter.recovery):
//  - none;
//  - spread (the ENMT482 report's rule): when every particle explains the step's sightings only
//    poorly (best per-sighting log-likelihood below collapse_loglik), scatter all particles
//    uniformly in a disc of spread_radius_m around the last estimate, heading within
//    +-spread_heading_rad of it;
//  - augmented (augmented MCL, Thrun, Burgard & Fox, Probabilistic Robotics, Table 8.3): keep
//    short- and long-term averages of the measurement likelihood, and at each resampling
//    replace each particle with probability max(0, 1 - w_fast / w_slow) (capped) by a pose drawn
//    from the sightings of the step (sensor resetting, Lenser & Veloso 2000) or uniformly over
//    the free space.
// The likelihood averaged is the per-sighting geometric mean exp(loglik / sightings), so steps
// with one and with two sightings are comparable.
#include "mcb/core/random.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

enum class RecoveryType { kNone, kSpread, kAugmented };
enum class InjectionType { kSightings, kUniform };

struct RecoveryParams {
  RecoveryType type = RecoveryType::kAugmented;
  // spread
  double collapse_loglik = -8.0;      // per sighting
  double spread_radius_m = 1.0;
  double spread_heading_rad = 0.5;
  // augmented
  double alpha_slow = 0.001;          // long-term average rate, 0 < alpha_slow << alpha_fast
  double alpha_fast = 0.1;
  double max_injection = 0.25;        // cap on the fraction replaced per resampling
  InjectionType injection = InjectionType::kSightings;
  double injection_bearing_sigma_rad = 0.3;  // spread of sensor-reset poses around the beacon
};

// The two running averages of augmented MCL (Table 8.3 lines 9-10).
class LikelihoodAverages {
 public:
  // Folds in this step's average likelihood; returns the injection probability (Table 8.3
  // line 12), capped at `cap`.
  double Update(double w_avg, double alpha_slow, double alpha_fast, double cap);
  double w_slow() const { return w_slow_; }
  double w_fast() const { return w_fast_; }

 private:
  double w_slow_ = 0.0, w_fast_ = 0.0;
};

// A robot pose consistent with one sighting: the beacon's map pose composed with the inverse of
// the sighting and of the camera offset, then turned about the beacon by a normal angle of
// sigma bearing_sigma_rad (keeping range and bearing) and moved in range by range_sigma_m.
Pose2 PoseFromSighting(const Beacon& beacon, const BeaconSighting& sighting,
                       const Pose2& camera_in_base, double bearing_sigma_rad,
                       double range_sigma_m, Rng& rng);

// The same for a range-bearing sighting (no orientation): the camera's heading is drawn
// uniformly, the camera put at the (noisy) range from the beacon along the sighting's bearing.
Pose2 PoseFromRangeBearing(const Beacon& beacon, const BeaconSighting& sighting,
                           const Pose2& camera_in_base, double range_sigma_m, Rng& rng);

}  // namespace mcb
