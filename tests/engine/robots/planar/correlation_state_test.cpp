// Correlated errors carried as filter state: the particle filter's Rao-Blackwellised landmark
// errors (landmark_error_state.h) claim the variance their estimate of a landmark's AR(1) error
// really has and follow their particles through resampling; the EKF's heading-drift state
// (planar_ekf.h, heading_drift_state) finds a constant heading-rate bias from the sightings, its
// camera and odometry calibration states (camera_range_state, odometry_state) a constant range
// offset and turn scale error, and the particle filter's shared camera state
// (camera_range_state.h) the range offset.
#include "mcb/robots/planar/landmark_error_state.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "mcb/core/random.h"
#include "mcb/robots/planar/camera_range_state.h"
#include "mcb/robots/planar/planar_ekf.h"

namespace mcb {
namespace {

BeaconSensorParams ConstantSigmaSensor(double range_sigma_m, double bearing_sigma_rad) {
  BeaconSensorParams s;
  s.range_sigma_m = range_sigma_m;
  s.bearing_sigma_rad = bearing_sigma_rad;
  s.sigma_grows_with_range = false;
  s.bearing_grows_with_range = false;
  s.use_orientation = false;
  s.loglik_floor = -1e9;  // no outlier floor: the linear-Gaussian model exactly
  return s;
}

BeaconMap OneBeacon() {
  BeaconMap map;
  Beacon b;
  b.id = 3;
  b.pose = {2.0, 0.0, 0.0};
  map.beacons.push_back(b);
  return map;
}

// Range errors sigma (sqrt(f) a + sqrt(1 - f) w), a a unit AR(1) (time constant tau), w white,
// on passes of 40 sightings 0.25 s apart (shorter than tau: where the variance discount
// over-discounts), seen from the true pose. Over 2000 passes the particles' mean of the error
// state must be off from a by what the shared variance claims (sampling error of the mean
// square of 2000 draws: 3.2%), and that variance must follow the scalar Kalman recursion.
TEST(LandmarkErrorState, ItsEstimateOfTheCorrelatedErrorIsAsGoodAsItsVarianceClaims) {
  constexpr double kFraction = 0.8, kTau = 5.0, kDt = 0.25, kSigma = 0.1;
  constexpr int kN = 40, kPasses = 2000;
  BeaconSensorParams sensor = ConstantSigmaSensor(kSigma, 0.05);
  sensor.correlation = {kFraction, kTau, 0.0, 1.0, CorrelationModel::kState};
  const BeaconMap map = OneBeacon();
  const double phi = std::exp(-kDt / kTau);
  Rng rng = MakeStream(23, 0, Purpose::kWorld);
  PlanarParticles particles(2);
  particles.x_m.setZero();
  particles.y_m.setZero();
  particles.heading_rad.setZero();
  const Eigen::ArrayXd hc = Eigen::ArrayXd::Ones(2), hs = Eigen::ArrayXd::Zero(2);
  SensorScratch scratch;
  double sum_sq = 0.0, claimed = 0.0;
  for (int pass = 0; pass < kPasses; ++pass) {
    LandmarkErrorState state;
    double a = rng.Normal();
    double p = 1.0;  // the scalar Kalman recursion, by hand
    const double h = kSigma * std::sqrt(kFraction), r = kSigma * kSigma * (1.0 - kFraction);
    for (int k = 0; k < kN; ++k) {
      if (k > 0) {
        a = phi * a + std::sqrt(1.0 - phi * phi) * rng.Normal();
        p = phi * phi * p + 1.0 - phi * phi;
      }
      const double e = kSigma * (std::sqrt(kFraction) * a + std::sqrt(1.0 - kFraction) * rng.Normal());
      const BeaconSighting z{3, 2.0 + e, 0.0, 0.0};
      const SightingCounts counts =
          state.Weigh(sensor, map, Pose2{}, &z, 1, k * kDt, hc, hs, particles, scratch);
      ASSERT_EQ(counts.used, 1);
      p -= p * h * h * p / (h * h * p + r);
      ASSERT_NEAR(state.RangeVariance(3), p, 1e-12) << k;
    }
    const double err = state.RangeMean(3, 0) - a;
    sum_sq += err * err;
    claimed = state.RangeVariance(3);
  }
  const double actual = sum_sq / kPasses;
  std::printf("  error state: mean square error %.4f, claimed variance %.4f\n", actual, claimed);
  EXPECT_GT(actual / claimed, 0.9);
  EXPECT_LT(actual / claimed, 1.1);
  EXPECT_LT(claimed, 0.5);  // the pass did teach it the landmark's error
}

TEST(LandmarkErrorState, MeansFollowTheirParticlesThroughResamplingAndDecayBetweenSightings) {
  BeaconSensorParams sensor = ConstantSigmaSensor(0.1, 0.05);
  sensor.correlation = {0.8, 5.0, 0.0, 1.0, CorrelationModel::kState};
  const BeaconMap map = OneBeacon();
  PlanarParticles particles(3);
  particles.x_m << 0.0, 0.1, -0.1;  // predicted ranges 2.0, 1.9, 2.1
  particles.y_m.setZero();
  particles.heading_rad.setZero();
  const Eigen::ArrayXd hc = Eigen::ArrayXd::Ones(3), hs = Eigen::ArrayXd::Zero(3);
  SensorScratch scratch;
  LandmarkErrorState state;
  const BeaconSighting z{3, 2.05, 0.0, 0.0};
  state.Weigh(sensor, map, Pose2{}, &z, 1, 0.0, hc, hs, particles, scratch);
  const double m0 = state.RangeMean(3, 0), m1 = state.RangeMean(3, 1), m2 = state.RangeMean(3, 2);
  EXPECT_GT(m1, m0);  // the particle that predicts the shortest range sees the largest error
  EXPECT_LT(m2, 0.0);
  state.Gather({2, 2, 1});
  EXPECT_EQ(state.RangeMean(3, 0), m2);
  EXPECT_EQ(state.RangeMean(3, 1), m2);
  EXPECT_EQ(state.RangeMean(3, 2), m1);
  // 5 s later (one time constant) the next sighting first decays the state (mean times q,
  // variance q^2 p + 1 - q^2), then updates it: the particles now all predict the observed
  // range, so each innovation is just -h q m.
  const double p0 = state.RangeVariance(3), q = std::exp(-1.0);
  particles.x_m.setZero();
  const BeaconSighting z2{3, 2.0, 0.0, 0.0};
  state.Weigh(sensor, map, Pose2{}, &z2, 1, 5.0, hc, hs, particles, scratch);
  const double pp = q * q * p0 + 1.0 - q * q, h = 0.1 * std::sqrt(0.8), r = 0.01 * 0.2;
  EXPECT_NEAR(state.RangeVariance(3), pp - pp * h * h * pp / (h * h * pp + r), 1e-12);
  // Innovation -h q m: the mean moves from q m towards 0 by the gain.
  const double gain = pp * h / (h * h * pp + r);
  EXPECT_NEAR(state.RangeMean(3, 0), q * m2 - gain * h * q * m2, 1e-12);
}

// A robot drives a circle (0.2 m/s, odometry turn rate 0.1 rad/s, or alternating between 0.1 and
// 0.2 rad/s every 10 s when `alternate`, so that a turn scale error and a drift per metre differ)
// for 120 s among four beacons, sighting all four every 0.5 s (range sigma 0.05 m, bearing 0.02
// rad). The truth turns (1 + turn_error) times the odometry's rate plus turn_bias_radps, and the
// camera's ranges read offset_m too long. Returns the EKF after the drive.
struct CircleWorld {
  std::uint64_t seed = 0;
  bool alternate = false;
  double turn_bias_radps = 0.0, turn_error = 0.0, offset_m = 0.0;
};
PlanarEkf DriveCircle(const PlanarEkfParams& params, const CircleWorld& world) {
  constexpr double kDt = 0.1, kV = 0.2, kW = 0.1;
  BeaconMap map;
  const double bx[] = {3, -3, 0, 0}, by[] = {0, 0, 3, -3};
  for (int i = 0; i < 4; ++i) {
    Beacon b;
    b.id = i;
    b.pose = {bx[i], by[i], 0.0};
    map.beacons.push_back(b);
  }
  PlanarEkf ekf(params, map, Pose2{});
  Pose2 truth{0.0, -2.0, 0.0};
  ekf.Init(truth);
  Rng rng = MakeStream(world.seed, 0, Purpose::kWorld);
  PlanarStep prev;
  prev.odom_v_mps = kV;
  prev.odom_w_radps = kW;
  for (int k = 1; k <= 1200; ++k) {
    if (world.alternate) prev.odom_w_radps = kW * (1 + (k / 100) % 2);
    const double turn = (prev.odom_w_radps * (1.0 + world.turn_error) + world.turn_bias_radps) * kDt;
    const double d = kV * kDt;
    truth.x_m += d * std::cos(truth.heading_rad + 0.5 * turn);
    truth.y_m += d * std::sin(truth.heading_rad + 0.5 * turn);
    truth.heading_rad += turn;
    PlanarStep cur = prev;
    cur.time_s = k * kDt;
    ekf.Predict(prev, cur);
    std::vector<BeaconSighting> z;
    if (k % 5 == 0) {
      for (const Beacon& b : map.beacons) {
        const double dx = b.pose.x_m - truth.x_m, dy = b.pose.y_m - truth.y_m;
        const double r = std::hypot(dx, dy) + world.offset_m + 0.05 * rng.Normal();
        const double bearing = std::atan2(dy, dx) - truth.heading_rad + 0.02 * rng.Normal();
        z.push_back({b.id, r * std::cos(bearing), r * std::sin(bearing), 0.0});
      }
    }
    ekf.Update(z.data(), static_cast<int>(z.size()), cur.time_s);
    prev = cur;
  }
  return ekf;
}

PlanarEkfParams CircleEkfParams() {
  PlanarEkfParams params;
  params.motion.rate = VelocityOdometryNoise{};
  params.motion.rate.q_v_m2ps = 1e-4;
  params.motion.rate.q_w_rad2ps = 1e-4;
  params.sensor = ConstantSigmaSensor(0.05, 0.02);
  params.gate_nis = 1e9;
  return params;
}

// The heading turns 0.01 rad/s more than the odometry says; the EKF's drift state must find that
// rate within three of its claimed sigmas and claim to know it to better than 0.003 rad/s.
TEST(PlanarEkfDriftState, FindsAConstantHeadingRateBiasFromTheSightings) {
  constexpr double kBias = 0.01;
  PlanarEkfParams params = CircleEkfParams();
  params.heading_drift_state = true;
  params.drift_sigma_radps = 0.02;
  params.drift_time_s = 1e4;  // practically a random walk
  const PlanarEkf ekf = DriveCircle(params, {.seed = 29, .turn_bias_radps = kBias});
  const double sd = std::sqrt(ekf.heading_drift_variance());
  std::printf("  drift estimate %.5f rad/s (truth %.3f), sigma %.5f\n", ekf.heading_drift_radps(),
              kBias, sd);
  EXPECT_NEAR(ekf.heading_drift_radps(), kBias, 3.0 * sd);
  EXPECT_LT(sd, 0.003);
  // Without the state the bias is not modelled: the drift reads 0.
  params.heading_drift_state = false;
  PlanarEkf plain(params, BeaconMap{}, Pose2{});
  plain.Init(Pose2{});
  EXPECT_EQ(plain.heading_drift_radps(), 0.0);
}

// Ranges 0.08 m too long: the EKF's camera state (prior sigma 0.1 m, constant) must find the
// offset within three of its claimed sigmas and claim to know it to better than 0.02 m; without
// the state it reads 0.
TEST(PlanarEkfCalibrationStates, FindsAConstantCameraRangeOffset) {
  constexpr double kOffset = 0.08;
  PlanarEkfParams params = CircleEkfParams();
  params.camera_range_state = true;
  params.camera_offset_sigma_m = 0.1;
  params.camera_scale_sigma = 0.01;
  params.camera_range_centre_m = 3.0;
  const PlanarEkf ekf = DriveCircle(params, {.seed = 31, .alternate = true, .offset_m = kOffset});
  const double sd = std::sqrt(ekf.camera_offset_variance());
  std::printf("  camera offset %.4f m (truth %.2f), sigma %.4f\n", ekf.camera_offset_m(), kOffset,
              sd);
  EXPECT_NEAR(ekf.camera_offset_m(), kOffset, 3.0 * sd);
  EXPECT_LT(sd, 0.02);
  params.camera_range_state = false;
  const PlanarEkf plain = DriveCircle(params, {.seed = 31, .alternate = true, .offset_m = kOffset});
  EXPECT_EQ(plain.camera_offset_m(), 0.0);
  EXPECT_EQ(ekf.w_scale_error(), 0.0);  // the odometry state is off
}

// The truth turns 10% more than the odometry says: the EKF's odometry state (prior sigmas 0.1)
// must find w_scale's error within three of its claimed sigmas and to better than 0.03.
TEST(PlanarEkfCalibrationStates, FindsAConstantTurnScaleError) {
  constexpr double kTurnError = 0.1;
  PlanarEkfParams params = CircleEkfParams();
  params.odometry_state = true;
  params.v_scale_sigma = params.w_scale_sigma = 0.1;
  params.turn_per_m_sigma = 0.05;
  const PlanarEkf ekf = DriveCircle(params, {.seed = 31, .alternate = true, .turn_error = kTurnError});
  const double sd = std::sqrt(ekf.w_scale_error_variance());
  std::printf("  w_scale error %.4f (truth %.2f), sigma %.4f\n", ekf.w_scale_error(), kTurnError,
              sd);
  EXPECT_NEAR(ekf.w_scale_error(), kTurnError, 3.0 * sd);
  EXPECT_LT(sd, 0.03);
  EXPECT_EQ(ekf.camera_offset_m(), 0.0);  // the camera state is off
}

// The particle filter's shared camera state: 400 sightings of one beacon 3-4.8 m away, 0.08 m too
// long, from a particle set around the truth (sigma 0.05 m). The offset must be found within
// three of its claimed sigmas, each sighting handed on with the range corrected by the state's
// estimate then, and its range variance widened by the state's uncertainty.
TEST(CameraRangeState, FindsAConstantRangeOffsetAndCorrectsTheSightings) {
  constexpr double kOffset = 0.08;
  const BeaconSensorParams sensor = ConstantSigmaSensor(0.05, 0.02);
  const BeaconMap map = OneBeacon();  // at (2, 0)
  CameraRangeState state;
  state.Reset({0.1, 0.01, 3.0, 0.0});
  Rng rng = MakeStream(37, 0, Purpose::kWorld);
  PlanarParticles p;
  p.Resize(200);
  Eigen::ArrayXd w = Eigen::ArrayXd::Constant(200, 1.0 / 200.0);
  Eigen::ArrayXd hc(200), hs(200);
  for (int k = 0; k < 400; ++k) {
    const double x = -1.0 - 2.0 * (k % 10) / 10.0;  // 3-4.8 m from the beacon
    for (Eigen::Index i = 0; i < p.size(); ++i) {
      p.x_m[i] = x + 0.05 * rng.Normal();
      p.y_m[i] = 0.05 * rng.Normal();
      p.heading_rad[i] = 0.0;
      hc[i] = 1.0;
      hs[i] = 0.0;
    }
    const double r_true = 2.0 - x, r_obs = r_true + kOffset + 0.05 * rng.Normal();
    BeaconSighting z{3, r_obs, 0.0, 0.0};
    VarianceFactors f;
    const double before = state.Correction(r_obs);
    state.CorrectAndUpdate(sensor, map, Pose2{}, 0.1 * k, p, w, hc, hs, &z, 1, &f);
    EXPECT_NEAR(z.x_m, r_obs - before, 1e-12);
    EXPECT_GT(f.range, 1.0);
  }
  const double offset = 0.1 * state.mean()[0], sd = 0.1 * std::sqrt(state.covariance()(0, 0));
  std::printf("  shared camera offset %.4f m (truth %.2f), sigma %.4f\n", offset, kOffset, sd);
  EXPECT_NEAR(offset, kOffset, 3.0 * sd);
  EXPECT_LT(sd, 0.01);
}

}  // namespace
}  // namespace mcb
