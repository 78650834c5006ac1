#pragma once
// Simulated MRCLAM runs: the recorded run's Vicon path as truth and its step times, with velocity
// odometry and range-bearing sightings drawn from a noise fit (mrclam_noise_fit.h), so a scenario
// can be run recorded and simulated side by side.
//  - Truth: the recorded reference at every step; steps without one (Vicon gaps) are filled by
//    linear interpolation between the valid steps around them (held at the ends). Every
//    simulated step has truth.
//  - Odometry from step k to k+1 (dt): the truth's forward displacement d (along the mean
//    heading) and turn t, each with its noise (d_m = d + sqrt(q_v dt) n1, t_m = t + sqrt(q_w dt)
//    n2), measured as the (v, w) from which the filters' model (planar_motion_model.h,
//    VelocityOdometryNoise) predicts d_m and t_m: its fitted scales, drift and loss in turns
//    are the truth. Of each noise variance the fit's odometry_correlation fraction f is drawn
//    as a slowly varying rate instead of white (mrclam_noise_fit.h: the drift and scale that
//    change along a run): d_m = d + sqrt((1 - f) q_v dt) n1 + sqrt(f q_v / W) dt g(t), g a
//    unit-variance Gauss-Markov process with the fit's time constant, W the fit's window
//    (1 s), so consecutive windows' errors correlate about f exp(-dt / time_s) as measured;
//    the turn likewise.
//  - Sightings: the recorded ones (same steps, same landmarks; the camera's real visibility),
//    re-measured from the truth: range r + bias + sigma_r(r) e, with probability
//    range_outlier_fraction an independent sigma_r(r) x 5 n instead (the heavy tail); bearing
//    likewise with its sigma and outlier fraction. The core error e is serially correlated per
//    landmark as the fit measured it (sighting_correlation.h): e = sqrt(f) c + sqrt(1 - f) n,
//    c a unit-variance AR(1) per landmark and quantity, c' = q c + sqrt(1 - q^2) n', q =
//    exp(-dt / time_s), dt the time since the landmark's previous sighting (its first: c = n'),
//    so two sightings dt apart correlate f exp(-dt / time_s). The draws per sighting are the
//    same six numbers in the same order whatever the correlation (fraction 0: independent).
// Every random number comes from the Rng& passed in (the trial's world stream).
#include <vector>

#include "mcb/core/random.h"
#include "mcb/robots/planar/mrclam_noise_fit.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

class MrclamSimulator {
 public:
  MrclamSimulator(const PlanarRun& recorded, const BeaconMap& map, const MrclamNoiseFit& noise);
  PlanarRun Generate(Rng& world) const;
  const MrclamNoiseFit& noise() const { return noise_; }

 private:
  PlanarRun template_;         // the recorded run with filled-in truth
  const BeaconMap map_;
  MrclamNoiseFit noise_;
};

}  // namespace mcb
