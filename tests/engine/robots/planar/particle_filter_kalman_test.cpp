// A linear-Gaussian 1-D case inside the planar filter: the robot drives along x with heading 0
// and no rotation noise, and ranges a beacon on the x axis (range = 100 - x, Gaussian, no growth
// with range), so the exact posterior is the Kalman filter's. The particle filter's mean and
// variance must approach it as N grows.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "mcb/robots/planar/particle_filter.h"

namespace mcb {
namespace {

struct Moments {
  std::vector<double> mean, var;
};

constexpr int kSteps = 60;
constexpr double kQ = 0.2, kR = 0.5, kP0 = 1.0, kU = 0.1;

std::vector<double> Ranges() {
  Rng world = MakeStream(21, 0, Purpose::kWorld);
  std::vector<double> z;
  double x = 0.3;  // true start, drawn "from the prior"
  for (int k = 0; k < kSteps; ++k) {
    if (k > 0) x += kU + kQ * world.Normal();
    z.push_back(100.0 - x + kR * world.Normal());
  }
  return z;
}

Moments Kalman(const std::vector<double>& z) {
  Moments m;
  double x = 0.0, P = kP0 * kP0;
  for (int k = 0; k < kSteps; ++k) {
    if (k > 0) {
      x += kU;
      P += kQ * kQ;
    }
    // z = 100 - x + v: H = -1.
    const double S = P + kR * kR, K = -P / S;
    x += K * (z[static_cast<std::size_t>(k)] - (100.0 - x));
    P = (1.0 + K) * P;
    m.mean.push_back(x);
    m.var.push_back(P);
  }
  return m;
}

Moments Particles(const std::vector<double>& z, int n) {
  ParticleFilterParams p;
  p.particles = n;
  p.motion = MotionModelParams{};  // the plain bootstrap filter, none of the defaults' extras
  p.sensor = BeaconSensorParams{};
  p.regularization = 0.0;
  p.motion.type = MotionModelType::kOdometry;
  p.motion.odometry = {0.0, 0.0, 0.0, 0.0, 0.0, kQ};
  p.sensor.range_sigma_m = kR;
  p.sensor.bearing_sigma_rad = 1.0;  // bearing error is exactly 0 here
  p.sensor.sigma_grows_with_range = false;
  p.sensor.loglik_floor = -1e9;
  p.sensor.max_range_m = 1000.0;
  p.recovery.type = RecoveryType::kNone;
  p.init.sigma = {kP0, 0.0, 0.0};
  BeaconMap map;
  map.beacons.push_back({0, {100.0, 0.0, 0.0}, Eigen::Matrix3d::Zero()});
  PlanarParticleFilter pf(p, map, Pose2{}, MakeFreeSpace(nullptr, map, 1.0));
  Rng init = MakeStream(22, static_cast<std::uint64_t>(n), Purpose::kInit);
  Rng rng = MakeStream(22, static_cast<std::uint64_t>(n), Purpose::kFilter);
  pf.InitAroundPose(Pose2{}, init);
  Moments m;
  PlanarStep prev;
  for (int k = 0; k < kSteps; ++k) {
    PlanarStep cur;
    cur.time_s = k * 0.1;
    cur.odom = {k * kU, 0.0, 0.0};
    if (k > 0) pf.Predict(prev, cur, rng);
    const BeaconSighting s{0, z[static_cast<std::size_t>(k)], 0.0, 0.0};
    pf.Update(&s, 1, rng);
    const PoseBelief b = pf.Estimate();
    m.mean.push_back(b.mean.x_m);
    m.var.push_back(b.covariance(0, 0));
    prev = cur;
  }
  return m;
}

// The statistic is the RMS over steps 5..59 of the mean error (in posterior standard
// deviations) and of the relative variance error. A PF's Monte Carlo error is ~ c / sqrt(N) with
// c a few units here, larger after a surprising range (weight collapse: steps 55-59 of this
// record), so the bounds at N = 100000 are 0.03 and 0.04 (about 3x the measured 0.010-0.015 on
// this seed) and the error must fall from N = 300 to 3000 to 100000.
TEST(ParticleFilterVsKalman, MeanAndVarianceConvergeToTheKalmanFilterAsNGrows) {
  const std::vector<double> z = Ranges();
  const Moments kf = Kalman(z);
  double prev_err = INFINITY;
  for (int n : {300, 3000, 100000}) {
    const Moments pf = Particles(z, n);
    double mean_sq = 0, var_sq = 0;
    int count = 0;
    for (int k = 5; k < kSteps; ++k) {
      const auto i = static_cast<std::size_t>(k);
      const double dm = (pf.mean[i] - kf.mean[i]) / std::sqrt(kf.var[i]);
      const double dv = pf.var[i] / kf.var[i] - 1.0;
      mean_sq += dm * dm;
      var_sq += dv * dv;
      ++count;
    }
    const double mean_err = std::sqrt(mean_sq / count), var_err = std::sqrt(var_sq / count);
    std::printf("  N = %d: RMS mean error %.4f sd, RMS variance error %.4f\n", n, mean_err, var_err);
    EXPECT_LT(mean_err + var_err, prev_err) << "N = " << n;
    prev_err = mean_err + var_err;
    if (n == 100000) {
      EXPECT_LT(mean_err, 0.03);
      EXPECT_LT(var_err, 0.04);
    }
  }
}

}  // namespace
}  // namespace mcb
