#pragma once
// The planar filters' default noise (EKF and particle filter): the models `mcbench calibrate --robot planar` fits on the
// bundled lab run (enmt482/planar/data.csv against its cleaned SLAM reference; the fit is
// planar_noise_fit.h), which are also the models the simulated lab runs draw from. So the
// filter's model is the calibration by construction, not a hand-tuned choice; a test refits the
// run and checks these numbers (lab_calibrated_noise_test.cpp).
//  - sightings: sigma(r) = a + b r for range and bearing (orientation: b r), no other growth;
//  - odometry: the fitted rot1-trans-rot2 alphas, no per-step floors (the fit has none), and the
//    fitted scale biases (translation +1.43%, rotation -0.34%), taken out of each increment.
// The course's hand-set values (range 0.07 m and bearing 0.05 rad per m of range beyond 1 m,
// alphas 5e-4, 5e-4, 5e-4, 1e-4, floors 0.002) stay the BeaconSensorParams / OdometryNoise
// struct defaults and are the named variant scenarios/jobs/lab-{ekf,pf}-course-noise.json.
// On MRCLAM sources the fitted_noise option replaces the sensor and velocity-odometry noise
// (mrclam_noise_fit.h).
#include "mcb/robots/planar/beacon_sensor_model.h"
#include "mcb/robots/planar/planar_motion_model.h"

namespace mcb {

inline BeaconSensorParams LabCalibratedSensor() {
  BeaconSensorParams s;
  s.sigma_grows_with_range = false;
  s.bearing_grows_with_range = false;
  s.range_sigma_m = 0.0111;
  s.range_sigma_per_m = 0.0285;
  s.bearing_sigma_rad = 0.0125;
  s.bearing_sigma_per_m = 0.0;
  s.heading_sigma_rad = 1e-6;
  s.heading_sigma_per_m = 0.0251;
  return s;
}

inline OdometryNoise LabCalibratedOdometry() {
  OdometryNoise o;
  o.alpha1 = 8.46e-6;
  o.alpha2 = 9.92e-4;
  o.alpha3 = 2.53e-2;
  o.alpha4 = 1.57e-5;
  o.rot_floor_rad = 0.0;
  o.trans_floor_m = 0.0;
  o.translation_bias = 0.0143;
  o.rotation_bias = -0.0034;
  return o;
}

inline MotionModelParams LabCalibratedMotion() {
  MotionModelParams m;
  m.odometry = LabCalibratedOdometry();
  return m;
}

}  // namespace mcb
