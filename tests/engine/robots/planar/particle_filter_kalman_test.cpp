// A linear-Gaussian 1-D case inside the planar filter: the robot drives along x with heading 0
// and no rotation noise, and ranges a beacon on the x axis (range = 100 - x, Gaussian, no growth
// with range), so the exact posterior is the Kalman filter's. The particle filter's mean and
// variance must approach it as N grows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "mcb/robots/planar/particle_filter.h"

namespace mcb {
namespace {

struct Moments {
  std::vector<double> mean, var;
  std::vector<double> mean_error;  // the filter's Monte Carlo variance of its mean (x)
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

// The filter's stream is (22, stream); variance_lag as in ParticleFilterParams.
Moments Particles(const std::vector<double>& z, int n, std::uint64_t stream,
                  int variance_lag = ParticleFilterParams{}.variance_lag) {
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
  p.variance_lag = variance_lag;
  BeaconMap map;
  map.beacons.push_back({0, {100.0, 0.0, 0.0}, Eigen::Matrix3d::Zero()});
  PlanarParticleFilter pf(p, map, Pose2{}, MakeFreeSpace(nullptr, map, 1.0));
  Rng init = MakeStream(22, stream, Purpose::kInit);
  Rng rng = MakeStream(22, stream, Purpose::kFilter);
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
    m.var.push_back(b.spread(0, 0));
    m.mean_error.push_back(b.mean_error(0, 0));  // the posterior spread (covariance adds the mean's Monte Carlo error)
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
    const Moments pf = Particles(z, n, static_cast<std::uint64_t>(n));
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

// The Monte Carlo error of the mean, where the answer is known: the exact posterior mean is the
// Kalman filter's, so over many runs of the filter (own streams) on the same ranges the mean
// square of (PF mean - Kalman mean) at a step is the variance the filter should report as its
// mean's error (PoseBelief::mean_error, particle_lineage.h). N = 100 (the error is then 1-3% of
// the posterior variance), 400 runs, steps 5..59: the median over steps of reported / scattered
// is near 1 (0.84 with the default lag; 400 runs: each step's scatter to about 7%). The exception is the few steps where one surprising
// range gives all the weight to a few particles (steps 23, 47, 56: scatter 2-10x the reported):
// no estimate from the set sees what its particles do not reach (the planar filter's
// progressive correction, tempering.h, is for those; it needs regularisation, off here).
TEST(ParticleFilterVsKalman, ReportedMeanErrorMatchesTheMonteCarloScatterOfTheMean) {
  const std::vector<double> z = Ranges();
  const Moments kf = Kalman(z);
  constexpr int kRuns = 400, kN = 100, kFirst = 5;
  std::vector<double> scatter(kSteps, 0.0), reported(kSteps, 0.0);
  for (int r = 0; r < kRuns; ++r) {
    const Moments pf = Particles(z, kN, 1000 + static_cast<std::uint64_t>(r));
    for (int k = kFirst; k < kSteps; ++k) {
      const auto i = static_cast<std::size_t>(k);
      scatter[i] += (pf.mean[i] - kf.mean[i]) * (pf.mean[i] - kf.mean[i]);
      reported[i] += pf.mean_error[i];
    }
  }
  std::vector<double> ratio;
  for (int k = kFirst; k < kSteps; ++k)
    ratio.push_back(reported[static_cast<std::size_t>(k)] / scatter[static_cast<std::size_t>(k)]);
  std::sort(ratio.begin(), ratio.end());
  const double median = ratio[ratio.size() / 2];
  std::printf("  reported / scattered mean error, median over steps %.3f\n", median);
  EXPECT_GT(median, 0.75);
  EXPECT_LT(median, 1.33);
  // Without the ancestry (variance_lag 0) nothing is reported.
  EXPECT_EQ(Particles(z, kN, 1000, 0).mean_error[30], 0.0);
}

}  // namespace
}  // namespace mcb
