#pragma once
// Sampling motion models of the planar robot (Thrun, Burgard & Fox, Probabilistic Robotics):
//  - odometry: the odometry increment between two steps as rot1-trans-rot2 (Table 5.6), noise
//    variances alpha1 rot1^2 + alpha2 trans^2 (rotations) and alpha3 trans^2 + alpha4
//    (rot1^2 + rot2^2) (translation), plus a small per-step floor;
//  - velocity: the commanded (v, w) over dt with Table 5.3 noise (alpha1..alpha6 in variance
//    form, plus a floor);
//  - combined: odometry, except on a step where the odometry disagrees with the commands by
//    more than a gate (a wheel-slip burst or a false odometry jump): that step uses velocity.
// Frames: odometry poses in any one fixed frame (the increment is frame invariant); particles in
// the map frame. Units: m, rad, s. All noise comes from the Rng& passed in.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "mcb/core/random.h"
#include "mcb/robots/planar/planar_particles.h"
#include "mcb/robots/planar/odometry_increment.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

enum class MotionModelType { kOdometry, kVelocity, kCombined };

struct OdometryNoise {
  // Defaults tuned on the recorded lab run (ENMT482 planar data.csv), see planar_point.cpp.
  double alpha1 = 0.0005;  // rad^2 of rotation noise per rad^2 of rotation
  double alpha2 = 0.0005;  // rad^2 of rotation noise per m^2 of translation
  double alpha3 = 0.0005;  // m^2 of translation noise per m^2 of translation
  double alpha4 = 0.0001;  // m^2 of translation noise per rad^2 of rotation
  double rot_floor_rad = 0.002;   // standard deviation added to each rotation every step
  double trans_floor_m = 0.002;   // standard deviation added to the translation every step
  // Systematic scale error of the odometry: it reports (1 + bias) times the true translation and
  // rotations (planar_noise_fit.h fits both; the simulator draws with them). The filters divide
  // each increment by (1 + bias) before using it (RemoveOdometryBias). 0: no correction.
  double translation_bias = 0.0;
  double rotation_bias = 0.0;
};

// The increment with the odometry's scale bias taken out: rot1, rot2 / (1 + rotation_bias),
// trans / (1 + translation_bias).
inline OdometryIncrement RemoveOdometryBias(OdometryIncrement inc, const OdometryNoise& noise) {
  inc.rot1_rad /= 1.0 + noise.rotation_bias;
  inc.trans_m /= 1.0 + noise.translation_bias;
  inc.rot2_rad /= 1.0 + noise.rotation_bias;
  return inc;
}

// The standard deviations of an increment's noise (Table 5.6 lines 5-7 plus the floors):
// sd_rot1 = sqrt(a1 rot1^2 + a2 trans^2) + rot_floor, sd_trans = sqrt(a3 trans^2 + a4 (rot1^2 +
// rot2^2)) + trans_floor, sd_rot2 = sqrt(a1 rot2^2 + a2 trans^2) + rot_floor. One rule for the
// particle filter's sampling and the EKF's linearised noise.
struct OdometrySigmas {
  double rot1_rad = 0.0, trans_m = 0.0, rot2_rad = 0.0;
};
OdometrySigmas OdometryNoiseSigmas(const OdometryIncrement& inc, const OdometryNoise& noise);

// The noise of the bias-corrected increment RemoveOdometryBias(reading), in its own (true) units:
// OdometryNoiseSigmas at the reading itself, divided by (1 + bias) as the increment is. The
// alphas are the reading's: the fit regresses the reading's error (reading - (1 + bias) truth)
// on the reading's own rot^2 and trans^2 (planar_noise_fit.cpp), and the simulator draws that
// error at the reported increment. Evaluated at the corrected increment instead, the rotation
// noise's alpha2 part would come out ((1 + rotation_bias) / (1 + translation_bias))^2 times the
// true variance (the lab fit: 0.965, a heading noise 3.5% too small). Equal to
// OdometryNoiseSigmas(reading) when both biases are 0.
OdometrySigmas CorrectedOdometrySigmas(const OdometryIncrement& reading, const OdometryNoise& noise);

struct VelocityNoise {
  // Thrun Table 5.3: var(v) = a1 v^2 + a2 w^2, var(w) = a3 v^2 + a4 w^2, var(gamma) = a5 v^2 +
  // a6 w^2 (gamma: final rotation rate). Units m^2/s^2, rad^2/s^2 per (m/s)^2 or (rad/s)^2.
  double alpha1 = 0.05, alpha2 = 0.01, alpha3 = 0.05, alpha4 = 0.05, alpha5 = 0.01, alpha6 = 0.01;
  double v_floor_mps = 0.01, w_floor_radps = 0.01;
};

// Velocity odometry (MRCLAM: measured forward and angular speed held over dt), noise per unit
// time, not per step (so the result does not depend on the odometry rate). Over dt the turn is
// t = w_scale w dt and the forward displacement d = v_scale v dt + forward_per_rad |t| (towards
// zero, never past it), plus N(0, q_v dt); the turn gains turn_per_m d plus N(0, q_w dt),
// independent; the move is along heading + turn / 2. The scales take out a calibration bias of
// the wheel odometry; forward_per_rad (m/rad, < 0) the distance the robot's centre does not make
// good while it turns (the measured speed is not the centre's in a turn); turn_per_m a
// differential drive's heading drift per metre driven from unequal wheel diameters (Borenstein &
// Feng 1996, UMBmark's type-A error E_d). Fitted: mrclam_noise_fit.h.
struct VelocityOdometryNoise {
  double v_scale = 1.0, w_scale = 1.0;
  double forward_per_rad = 0.0;  // m/rad
  double turn_per_m = 0.0;       // rad/m
  double q_v_m2ps = 1e-4;        // m^2/s
  double q_w_rad2ps = 1e-3;      // rad^2/s
  // Turn variance per radian turned (rad^2/rad), on top of q_w per second: the turn error grows
  // with the angle turned (wheel slip; Thrun's alpha1 for the velocity model). 0: per time only.
  double q_w_per_rad = 0.0;
  // The mean displacement and turn over dt_s for measured (v, w).
  double Displacement(double v, double w, double dt_s) const {
    const double d = v_scale * v * dt_s, loss = forward_per_rad * std::abs(w_scale * w * dt_s);
    if (d > 0.0) return std::max(0.0, d + loss);
    if (d < 0.0) return std::min(0.0, d - loss);
    return 0.0;
  }
  double Turn(double v, double w, double dt_s) const {
    return w_scale * w * dt_s + turn_per_m * Displacement(v, w, dt_s);
  }
  // Standard deviations of the displacement and the turn over dt_s.
  double DisplacementSigma(double /*v*/, double dt_s) const { return std::sqrt(q_v_m2ps * dt_s); }
  double TurnSigma(double w, double dt_s) const {
    return std::sqrt(q_w_rad2ps * dt_s + q_w_per_rad * std::abs(w_scale * w * dt_s));
  }
};

struct MotionModelParams {
  MotionModelType type = MotionModelType::kCombined;  // for pose odometry; velocity odometry
                                                      // always uses `rate` below
  VelocityOdometryNoise rate;
  OdometryNoise odometry;
  VelocityNoise velocity;
  // Combined model: a step whose odometry translation differs from |v_cmd| dt by more than
  // gate_trans_m, or whose rotation differs from w_cmd dt by more than gate_rot_rad, is moved
  // by the velocity model instead.
  double gate_trans_m = 0.3;
  double gate_rot_rad = 0.6;
};

// Scratch columns reused every step (no allocation once sized). After SampleOdometryMotion or
// SampleVelocityMotion, c and s hold cos and sin of the particles' new headings (a few ulp from
// libm's), which the filter takes over instead of computing them again.
struct MotionScratch {
  Eigen::ArrayXd n1, n2, n3, heading1, c, s;
  void Resize(Eigen::Index n);
};

// True when the odometry increment agrees with the commands within the gates.
bool OdometryAgreesWithCommands(const OdometryIncrement& inc, double v_cmd_mps,
                                double w_cmd_radps, double dt_s, const MotionModelParams& p);

// Moves every particle by the odometry `reading` with its bias taken out (RemoveOdometryBias),
// with rot1/trans/rot2 noise drawn per particle (CorrectedOdometrySigmas of the reading).
void SampleOdometryMotion(const OdometryIncrement& reading, const OdometryNoise& noise,
                          PlanarParticles& particles, MotionScratch& scratch, Rng& rng);

// Moves every particle along the arc of the noisy command (v, w) for dt_s.
void SampleVelocityMotion(double v_mps, double w_radps, double dt_s, const VelocityNoise& noise,
                          PlanarParticles& particles, MotionScratch& scratch, Rng& rng);

// Moves every particle by velocity odometry (v, w) held over dt_s (VelocityOdometryNoise).
void SampleVelocityOdometryMotion(double v_mps, double w_radps, double dt_s,
                                  const VelocityOdometryNoise& noise, PlanarParticles& particles,
                                  MotionScratch& scratch, Rng& rng);

// The same moves on the particles [begin, end) only, with their noise drawn from `rng` for
// that block (the filter's large-N path, particle_filter.h: each block with its own stream).
// The scratch must already have the set's size; the block's c and s are filled as above.
struct ParticleRange {
  Eigen::Index begin = 0, end = 0;
};
void SampleOdometryMotion(const OdometryIncrement& reading, const OdometryNoise& noise,
                          PlanarParticles& particles, MotionScratch& scratch, Rng& rng,
                          ParticleRange range);
void SampleVelocityMotion(double v_mps, double w_radps, double dt_s, const VelocityNoise& noise,
                          PlanarParticles& particles, MotionScratch& scratch, Rng& rng,
                          ParticleRange range);
void SampleVelocityOdometryMotion(double v_mps, double w_radps, double dt_s,
                                  const VelocityOdometryNoise& noise, PlanarParticles& particles,
                                  MotionScratch& scratch, Rng& rng, ParticleRange range);

// Wraps every heading into [-pi, pi) (vectorised form of WrapAngle).
void WrapHeadings(Eigen::ArrayXd& heading_rad);

}  // namespace mcb
