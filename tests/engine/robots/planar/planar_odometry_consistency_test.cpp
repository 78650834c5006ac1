// One odometry step, many readings: the error of the filters' predict against the simulator's
// truth must have the covariance the filters claim. A two-step path (the true step fixed) goes
// through the real PlanarSimulator, which draws the odometry reading; each reading is applied by
// the real PlanarEkf and PlanarParticleFilter from a start belief N(x0, P0) with x0 drawn about
// the true start, and the error of the predicted mean against the true end pose is judged by its
// NEES. For a consistent predict M draws of NEES sum to chi-square(3 M): the test bounds ANEES per
// dof by that distribution's 99.9% interval. The steps are the kinds where lab-sim's per-step
// ANEES left its band (README "Consistency"): a slow turn whose base frame moves sideways (the
// recorded odometry's point is about 12 cm from the turning axis), with a full and a short step,
// and a straight dead-reckoning step while turning.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "mcb/core/angle.h"
#include "mcb/core/random.h"
#include "mcb/robots/planar/lab_calibrated_noise.h"
#include "mcb/robots/planar/particle_filter.h"
#include "mcb/robots/planar/planar_ekf.h"
#include "mcb/robots/planar/planar_simulator.h"
#include "mcb/stats/chi_square.h"

namespace mcb {
namespace {

// The lab calibration as the simulator's odometry model (no sightings: no beacons).
PlanarNoiseModel OdoStepModel() {
  const OdometryNoise o = LabCalibratedOdometry();
  PlanarNoiseModel m;
  m.alpha1 = o.alpha1;
  m.alpha2 = o.alpha2;
  m.alpha3 = o.alpha3;
  m.alpha4 = o.alpha4;
  m.translation_bias = o.translation_bias;
  m.rotation_bias = o.rotation_bias;
  return m;
}

// A recorded path of two steps, from `start` by the relative pose `step` (truth = reference).
PlanarRun OdoStepPath(const Pose2& start, const Pose2& step) {
  PlanarRun run;
  run.steps.resize(2);
  run.steps[0].reference = start;
  run.steps[1].reference = Compose(start, step);
  run.steps[1].time_s = 0.1;
  for (auto& s : run.steps) {
    s.odom = s.reference;
    s.reference_valid = true;
  }
  return run;
}

struct OdoStepNees {
  double ekf = 0.0, pf = 0.0;  // ANEES per dof over the draws
};

// M readings of the step; P0 = diag(s0)^2 is the start belief of both filters.
OdoStepNees OdoStepAnees(const Pose2& step, int draws) {
  const Pose2 start{1.0, 2.0, 0.3};
  const BeaconMap no_beacons;
  const PlanarSimulator sim(OdoStepPath(start, step), no_beacons, OdoStepModel(), Pose2{}, {},
                            /*smooth_steps=*/0);
  const std::array<double, 3> s0{0.003, 0.003, 0.003};
  PlanarEkfParams ep;
  ep.motion.type = MotionModelType::kOdometry;
  ep.init_sigma = s0;
  ParticleFilterParams pp;
  pp.motion.type = MotionModelType::kOdometry;
  pp.init.sigma = s0;
  pp.particles = 2000;
  const FreeSpace free_space = MakeFreeSpace(nullptr, no_beacons, 1.0);
  OdoStepNees out;
  for (int d = 0; d < draws; ++d) {
    Rng world = MakeStream(41, static_cast<std::uint64_t>(d), Purpose::kWorld);
    Rng filter = MakeStream(41, static_cast<std::uint64_t>(d), Purpose::kFilter);
    const PlanarRun r = sim.Generate(world);
    const Pose2 truth = r.steps[1].reference;
    const Pose2 x0{start.x_m + s0[0] * filter.Normal(), start.y_m + s0[1] * filter.Normal(),
                   WrapAngle(start.heading_rad + s0[2] * filter.Normal())};
    auto nees = [&truth](const Pose2& m, const Eigen::Matrix3d& P) {
      const Eigen::Vector3d e(truth.x_m - m.x_m, truth.y_m - m.y_m,
                              AngleDiff(truth.heading_rad, m.heading_rad));
      return e.dot(P.inverse() * e) / 3.0;
    };
    PlanarEkf ekf(ep, no_beacons, Pose2{});
    ekf.Init(x0);
    ekf.Predict(r.steps[0], r.steps[1]);
    out.ekf += nees(ekf.mean(), ekf.covariance()) / draws;
    if (d % 4 == 0) {  // the particle filter on every fourth draw (2000 particles each)
      PlanarParticleFilter pf(pp, no_beacons, Pose2{}, free_space);
      pf.InitAroundPose(x0, filter);
      pf.Predict(r.steps[0], r.steps[1], filter);
      const PoseBelief b = pf.Estimate();
      out.pf += nees(b.mean, b.covariance) / ((draws + 3) / 4);
    }
  }
  return out;
}

// The two-sided 99.9% interval of ANEES per dof over `draws` NEES of `dof` each.
struct OdoAneesBand {
  double lo, hi;
};
OdoAneesBand OdoAneesBand999(int draws, int dof) {
  const int n = draws * dof;
  return {ChiSquareQuantile(0.0005, n) / n, ChiSquareQuantile(0.9995, n) / n};
}

void ExpectOdoStepConsistent(const Pose2& step, const char* what) {
  constexpr int kDraws = 2000;
  const OdoStepNees n = OdoStepAnees(step, kDraws);
  const OdoAneesBand ekf_band = OdoAneesBand999(kDraws, 3), pf_band = OdoAneesBand999(kDraws / 4, 3);
  EXPECT_GE(n.ekf, ekf_band.lo) << what << ": EKF ANEES " << n.ekf;
  EXPECT_LE(n.ekf, ekf_band.hi) << what << ": EKF ANEES " << n.ekf;
  EXPECT_GE(n.pf, pf_band.lo) << what << ": PF ANEES " << n.pf;
  EXPECT_LE(n.pf, pf_band.hi) << what << ": PF ANEES " << n.pf;
  std::printf("%s: EKF ANEES %.3f [%.3f, %.3f], PF %.3f [%.3f, %.3f]\n", what, n.ekf, ekf_band.lo,
              ekf_band.hi, n.pf, pf_band.lo, pf_band.hi);
}

// Lab-sim step 1449 of the recorded path: 7 mm at 1.0 rad to the right while turning 0.09 rad
// left (the trans noise is mostly alpha4's: 6 mm on a 7 mm step, so the reading's length crosses
// zero in about one draw in eight: the reverse-motion flip).
TEST(PlanarOdometryConsistency, AFullSidewaysStepOfASlowTurnIsPredictedWithItsCovariance) {
  ExpectOdoStepConsistent(Pose2{0.0067 * std::cos(-0.99), 0.0067 * std::sin(-0.99), 0.090},
                          "full sideways step");
}

// Lab-sim step 1441: 4.8 mm, almost all sideways, while turning 0.071 rad. Shorter than
// the 5 mm of the former turn-in-place rule, under which a decomposition kept only its forward
// 0.5 mm (odometry_increment.h: now one decomposition everywhere).
TEST(PlanarOdometryConsistency, AShortSidewaysStepOfASlowTurnIsPredictedWithItsCovariance) {
  ExpectOdoStepConsistent(Pose2{-0.0005, -0.0048, 0.071}, "short sideways step");
}

// Dead reckoning while turning (lab-sim 3136-3164): 25 mm ahead, 0.013 rad of turn.
TEST(PlanarOdometryConsistency, AStraightStepWhileTurningIsPredictedWithItsCovariance) {
  ExpectOdoStepConsistent(Pose2{0.025, -0.0015, 0.013}, "straight step while turning");
}

// The heading noise of a straight step, against the simulator's. A 5 cm straight step turns the
// robot only by noise, all of it alpha2's (rot1 = rot2 = 0), which the fit regresses and the
// simulator draws in the reading's units, at the reported increment (1 + bias) times the true one
// (planar_noise_fit.cpp, planar_simulator.cpp). The variance of the simulator's heading error in
// the true units, over M = 1e5 readings, must be what each filter predicts from the exact start
// (a negligible P0) for that reported increment: the EKF's P and the heading variance of 2e5
// particles, each within 2% (the empirical variance's relative standard error is sqrt(2 / M) =
// 0.45%, the particles' 0.3%). With the lab fit's biases (translation +1.43%, rotation -0.34%),
// noise evaluated at the bias-corrected increment instead of the reading is 3.5% too small.
// (Each reading's own variance, taken at its noisy translation, scatters with it: sqrt(alpha3) =
// 16%, so the mean of e^2 / P over readings is about 1 + 3 alpha3 = 1.08, not 1; the variance is
// compared at the mean reading here.)
TEST(PlanarOdometryConsistency, AStraightStepsHeadingNoiseIsTheSimulatorsAtTheReading) {
  const Pose2 start{1.0, 2.0, 0.3}, step{0.05, 0.0, 0.0};
  const BeaconMap no_beacons;
  const PlanarSimulator sim(OdoStepPath(start, step), no_beacons, OdoStepModel(), Pose2{}, {},
                            /*smooth_steps=*/0);
  constexpr int kDraws = 100000;
  double e2 = 0.0;
  for (int d = 0; d < kDraws; ++d) {
    Rng world = MakeStream(43, static_cast<std::uint64_t>(d), Purpose::kWorld);
    const PlanarRun r = sim.Generate(world);
    // The reading's turn, bias taken out, is the heading error (the true step does not turn).
    const double turn = AngleDiff(r.steps[1].odom.heading_rad, r.steps[0].odom.heading_rad) /
                        (1.0 + LabCalibratedOdometry().rotation_bias);
    e2 += turn * turn / kDraws;
  }
  // The mean reading: the step as the odometry reports it without noise.
  PlanarRun reported = OdoStepPath(start, step);
  reported.steps[1].odom =
      Compose(start, Pose2{(1.0 + LabCalibratedOdometry().translation_bias) * step.x_m, 0.0, 0.0});
  const std::array<double, 3> s0{1e-7, 1e-7, 1e-7};
  PlanarEkfParams ep;
  ep.motion.type = MotionModelType::kOdometry;
  ep.motion.odometry = LabCalibratedOdometry();
  ep.init_sigma = s0;
  PlanarEkf ekf(ep, no_beacons, Pose2{});
  ekf.Init(start);
  ekf.Predict(reported.steps[0], reported.steps[1]);
  ParticleFilterParams pp;
  pp.motion.type = MotionModelType::kOdometry;
  pp.motion.odometry = LabCalibratedOdometry();
  pp.init.sigma = s0;
  pp.particles = 200000;
  PlanarParticleFilter pf(pp, no_beacons, Pose2{}, MakeFreeSpace(nullptr, no_beacons, 1.0));
  Rng filter = MakeStream(43, 0, Purpose::kFilter);
  pf.InitAroundPose(start, filter);
  pf.Predict(reported.steps[0], reported.steps[1], filter);
  const double ekf_var = ekf.covariance()(2, 2), pf_var = pf.Estimate().covariance(2, 2);
  std::printf("straight step heading variance: simulator %.4g, EKF %.4g (ratio %.4f), PF %.4g "
              "(ratio %.4f)\n", e2, ekf_var, e2 / ekf_var, pf_var, e2 / pf_var);
  EXPECT_NEAR(e2 / ekf_var, 1.0, 0.02);
  EXPECT_NEAR(e2 / pf_var, 1.0, 0.02);
}

}  // namespace
}  // namespace mcb
