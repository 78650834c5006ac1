// The planar EKF and particle filter judged by the point consistency tests
// (stats/consistency.h) on a near-linear Gaussian case drawn from the filters' own models:
// velocity odometry with additive Gaussian noise on displacement and turn
// (planar_motion_model.h, VelocityOdometryNoise) and range-bearing sightings with constant
// Gaussian noise, small against the distances (so linearisation errors are negligible). The
// verdict is known: the matched filter is consistent, R x 4 pessimistic, Q / 4 optimistic.
#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mcb/core/angle.h"
#include "mcb/core/random.h"
#include "mcb/robots/planar/particle_filter.h"
#include "mcb/robots/planar/planar_ekf.h"
#include "mcb/stats/consistency.h"

namespace mcb {
namespace {

constexpr double kDt = 0.1, kV = 0.3, kW = 0.15;
constexpr double kQv = 1e-3, kQw = 1e-3;          // m^2/s, rad^2/s
constexpr double kRange = 0.05, kBearing = 0.03;  // m, rad
constexpr int kRunSteps = 150;

BeaconMap Beacons() {
  BeaconMap map;
  const double xy[][2] = {{3, 0}, {0, 3}, {-3, 0}, {0, -3}, {2.5, 2.5}, {-2.5, -2.5}};
  for (int i = 0; i < 6; ++i) map.beacons.push_back({i, {xy[i][0], xy[i][1], 0.0}, Eigen::Matrix3d::Zero()});
  return map;
}

struct World {
  std::vector<PlanarStep> steps;
  std::vector<std::vector<BeaconSighting>> sightings;
  std::vector<Pose2> truth;
};

// Truth starts at the filters' initial pose plus a draw from their prior; the odometry reports
// the commanded (v, w), the truth moves by them plus N(0, q dt) (the filters' model).
World Simulate(const BeaconMap& map, const Pose2& start, const std::array<double, 3>& init_sigma,
               Rng& rng) {
  World w;
  Pose2 x{start.x_m + init_sigma[0] * rng.Normal(), start.y_m + init_sigma[1] * rng.Normal(),
          WrapAngle(start.heading_rad + init_sigma[2] * rng.Normal())};
  for (int k = 0; k < kRunSteps; ++k) {
    if (k > 0) {
      const double d = kV * kDt + std::sqrt(kQv * kDt) * rng.Normal();
      const double turn = kW * kDt + std::sqrt(kQw * kDt) * rng.Normal();
      const double hm = x.heading_rad + 0.5 * turn;
      x = {x.x_m + d * std::cos(hm), x.y_m + d * std::sin(hm), WrapAngle(x.heading_rad + turn)};
    }
    PlanarStep s;
    s.time_s = k * kDt;
    s.odom_v_mps = kV;
    s.odom_w_radps = kW;
    s.reference = x;
    s.reference_valid = true;
    std::vector<BeaconSighting> seen;
    for (const Beacon& b : map.beacons) {
      const double dx = b.pose.x_m - x.x_m, dy = b.pose.y_m - x.y_m;
      const double bearing = AngleDiff(std::atan2(dy, dx), x.heading_rad);
      if (std::fabs(bearing) > 1.2) continue;  // field of view
      const double r = std::hypot(dx, dy) + kRange * rng.Normal();
      const double bo = bearing + kBearing * rng.Normal();
      seen.push_back({b.id, r * std::cos(bo), r * std::sin(bo), 0.0});
    }
    w.steps.push_back(s);
    w.sightings.push_back(std::move(seen));
    w.truth.push_back(x);
  }
  return w;
}

struct Scales {
  double r = 1.0, q = 1.0;  // on the filter's R and Q (variances)
};

BeaconSensorParams Sensor(const Scales& s) {
  BeaconSensorParams p;
  p.range_sigma_m = kRange * std::sqrt(s.r);
  p.bearing_sigma_rad = kBearing * std::sqrt(s.r);
  p.sigma_grows_with_range = false;
  p.bearing_grows_with_range = false;
  p.use_orientation = false;
  p.range_bearing_only = true;
  return p;
}

MotionModelParams Motion(const Scales& s) {
  MotionModelParams m;
  m.rate.q_v_m2ps = kQv * s.q;
  m.rate.q_w_rad2ps = kQw * s.q;
  return m;
}

void Record(const Pose2& truth, const Pose2& mean, const Eigen::Matrix3d& P, double nis, int nis_dof,
            std::uint64_t k, TrialMetricsBuilder* b) {
  StepRecord r;
  r.step = k;
  r.has_truth = true;
  const Eigen::Vector3d e(mean.x_m - truth.x_m, mean.y_m - truth.y_m,
                          AngleDiff(mean.heading_rad, truth.heading_rad));
  r.position_error_m = std::hypot(e[0], e[1]);
  r.heading_error_rad = e[2];
  r.nees = e.dot(P.ldlt().solve(e));
  r.nees_dof = 3;
  if (nis_dof > 0) {
    r.nis = nis;
    r.nis_dof = nis_dof;
  }
  b->Add(r);
}

enum class FilterKind { kEkf, kParticle };

// The particle filter's options the tests vary (the rest: ParticleFilterParams' defaults).
struct PfOptions {
  double regularization = 0.0;
  int particles = 1000;
  bool tempering = ParticleFilterParams{}.tempering;
  int variance_lag = ParticleFilterParams{}.variance_lag;
};

PointConsistency RunPlanar(FilterKind kind, const Scales& s, int trials, std::uint64_t seed,
                           const PfOptions& pf_options = {}) {
  const BeaconMap map = Beacons();
  const Pose2 start{1.5, 0.0, 1.57};
  const std::array<double, 3> init_sigma{0.1, 0.1, 0.05};
  std::vector<TrialOutcome> outcomes;
  StepNeesSums sums;
  for (int t = 0; t < trials; ++t) {
    Rng world_rng = MakeStream(seed, static_cast<std::uint64_t>(t), Purpose::kWorld);
    const World w = Simulate(map, start, init_sigma, world_rng);
    TrialMetricsBuilder b(LostRule{1e9, 1, 1e9});
    if (kind == FilterKind::kEkf) {
      PlanarEkfParams p;
      p.motion = Motion(s);
      p.sensor = Sensor(s);
      p.gate_nis = 1e9;
      p.init_sigma = init_sigma;
      p.fitted_noise = false;
      PlanarEkf ekf(p, map, Pose2{});
      ekf.Init(start);
      for (int k = 0; k < kRunSteps; ++k) {
        if (k > 0) ekf.Predict(w.steps[k - 1], w.steps[k]);
        const auto& z = w.sightings[k];
        const EkfUpdateReport u = ekf.Update(z.data(), static_cast<int>(z.size()));
        Record(w.truth[k], ekf.mean(), ekf.covariance(), u.nis, u.nis_dof, static_cast<std::uint64_t>(k), &b);
      }
    } else {
      ParticleFilterParams p;
      p.particles = pf_options.particles;
      p.tempering = pf_options.tempering;
      p.variance_lag = pf_options.variance_lag;
      p.motion = Motion(s);
      p.sensor = Sensor(s);
      p.init.sigma = init_sigma;
      p.fitted_noise = false;
      p.regularization = pf_options.regularization;
      PlanarParticleFilter pf(p, map, Pose2{}, MakeFreeSpace(nullptr, map, 1.0));
      Rng init = MakeStream(seed, static_cast<std::uint64_t>(t), Purpose::kInit);
      Rng rng = MakeStream(seed, static_cast<std::uint64_t>(t), Purpose::kFilter);
      pf.InitAroundPose(start, init);
      for (int k = 0; k < kRunSteps; ++k) {
        if (k > 0) pf.Predict(w.steps[k - 1], w.steps[k], rng);
        const auto& z = w.sightings[k];
        pf.Update(z.data(), static_cast<int>(z.size()), rng);
        const PoseBelief e = pf.Estimate();
        Record(w.truth[k], e.mean, e.covariance, kNaN, 0, static_cast<std::uint64_t>(k), &b);
      }
    }
    outcomes.push_back(b.Finish());
    sums.Add(outcomes.back());
  }
  return TestPoint(outcomes, sums);
}

// 100 trials x 3 dof: the ANEES interval is chi2(300)/300 = [0.85, 1.17].
TEST(PlanarEkfConsistency, MatchedFilterIsJudgedConsistent) {
  const PointConsistency p = RunPlanar(FilterKind::kEkf, {}, 100, 5);
  EXPECT_EQ(p.nees.verdict, Verdict::kConsistent) << "ANEES " << p.nees.mean_per_dof;
  EXPECT_EQ(p.nis.verdict, Verdict::kConsistent) << "ANIS " << p.nis.mean_per_dof;
  EXPECT_TRUE(p.whiteness.white) << "autocorr " << p.whiteness.autocorr << " bound " << p.whiteness.bound95;
  EXPECT_GE(p.steps.fraction, 0.90);
}

TEST(PlanarEkfConsistency, MeasurementNoiseTimesFourIsJudgedPessimistic) {
  const PointConsistency p = RunPlanar(FilterKind::kEkf, {4.0, 1.0}, 100, 5);
  EXPECT_EQ(p.nees.verdict, Verdict::kPessimistic) << "ANEES " << p.nees.mean_per_dof;
  EXPECT_EQ(p.nis.verdict, Verdict::kPessimistic) << "ANIS " << p.nis.mean_per_dof;
}

TEST(PlanarEkfConsistency, ProcessNoiseOverFourIsJudgedOptimistic) {
  const PointConsistency p = RunPlanar(FilterKind::kEkf, {1.0, 0.25}, 100, 5);
  EXPECT_EQ(p.nees.verdict, Verdict::kOptimistic) << "ANEES " << p.nees.mean_per_dof;
  EXPECT_EQ(p.nis.verdict, Verdict::kOptimistic) << "ANIS " << p.nis.mean_per_dof;
}

// A gate that cannot lock the filter out: started 0.5 m and 0.4 rad off with a covariance that
// says 2 cm and 0.01 rad, the EKF gates every sighting out. Without re-acquisition it never uses one (the gate rejects
// the sightings that would pull it back); with it (the default, after 3 in a row) P is inflated
// until a sighting passes, and the filter converges onto the truth.
TEST(PlanarEkfConsistency, ReacquiresAfterItsGateLockedItOut) {
  const BeaconMap map = Beacons();
  const Pose2 start{1.5, 0.0, 1.57};
  Rng world_rng = MakeStream(7, 0, Purpose::kWorld);
  const World w = Simulate(map, start, {0.0, 0.0, 0.0}, world_rng);
  for (const int after : {0, PlanarEkfParams{}.reacquire_after}) {
    PlanarEkfParams p;
    p.motion = Motion({});
    p.sensor = Sensor({});
    p.init_sigma = {0.02, 0.02, 0.01};
    p.fitted_noise = false;
    p.reacquire_after = after;
    PlanarEkf ekf(p, map, Pose2{});
    ekf.Init({start.x_m + 0.4, start.y_m - 0.3, start.heading_rad + 0.4});
    int used = 0;
    for (int k = 0; k < kRunSteps; ++k) {
      if (k > 0) ekf.Predict(w.steps[k - 1], w.steps[k]);
      const auto& z = w.sightings[k];
      used += ekf.Update(z.data(), static_cast<int>(z.size())).used;
    }
    const double error = std::hypot(ekf.mean().x_m - w.truth.back().x_m,
                                    ekf.mean().y_m - w.truth.back().y_m);
    if (after == 0) {
      EXPECT_EQ(used, 0);  // locked out to the end (it dead-reckons)
    } else {
      EXPECT_GT(used, kRunSteps);  // most sightings used once it is back
      EXPECT_LT(error, 0.1);
    }
  }
}

// The particle filter with its default resampling and recovery; 40 trials (chi2(120)/120 =
// [0.76, 1.27]) keep each test at about a second. The likelihood of four sightings is narrow
// against the predicted spread, so resampling duplicates particles and the set's spread falls
// below the posterior's: without regularisation the matched filter is optimistic (ANEES 1.46,
// 0.44 of steps inside; 0.87 of steps with N = 5000). Regularisation at half the optimal
// bandwidth restores it (ANEES consistent, 0.81 of steps inside; the full bandwidth
// over-spreads in time: 0.55).
TEST(PlanarParticleFilterConsistency, WithoutRegularisationTheMatchedFilterIsOptimistic) {
  const PointConsistency p = RunPlanar(FilterKind::kParticle, {}, 40, 5);
  EXPECT_EQ(p.nees.verdict, Verdict::kOptimistic) << "ANEES " << p.nees.mean_per_dof;
}

TEST(PlanarParticleFilterConsistency, RegularisedMatchedFilterIsJudgedConsistent) {
  const PointConsistency p = RunPlanar(FilterKind::kParticle, {}, 40, 5, {.regularization = 0.5});
  EXPECT_EQ(p.nees.verdict, Verdict::kConsistent) << "ANEES " << p.nees.mean_per_dof;
  EXPECT_GE(p.steps.fraction, 0.75);
}

TEST(PlanarParticleFilterConsistency, MeasurementNoiseTimesFourIsJudgedPessimistic) {
  const PointConsistency p = RunPlanar(FilterKind::kParticle, {4.0, 1.0}, 40, 5, {.regularization = 0.5});
  EXPECT_EQ(p.nees.verdict, Verdict::kPessimistic) << "ANEES " << p.nees.mean_per_dof;
}

TEST(PlanarParticleFilterConsistency, ProcessNoiseOverFourIsJudgedOptimistic) {
  const PointConsistency p = RunPlanar(FilterKind::kParticle, {1.0, 0.25}, 40, 5, {.regularization = 0.5});
  EXPECT_EQ(p.nees.verdict, Verdict::kOptimistic) << "ANEES " << p.nees.mean_per_dof;
}

// A few particles (N = 300, the gate spec's count; 100 trials, interval [0.85, 1.17]): four
// sightings a step are narrow against the predicted set, so without the progressive correction
// the weight goes to a handful of particles, the reported spread is theirs and the estimate's
// Monte Carlo error is not in it (ANEES 1.18, 0.43 of steps inside). Each part alone helps
// (tempering 0.83, the mean's error 0.62 of steps); both make the filter consistent
// (ANEES 1.04, 0.89 of steps). N = 100 is still optimistic (ANEES 1.74).
TEST(PlanarParticleFilterConsistency, ProgressiveCorrectionAndMeanErrorKeepFewParticlesConsistent) {
  const PfOptions both{.regularization = 0.5, .particles = 300};
  PfOptions tempering_only = both, mean_error_only = both, neither = both;
  tempering_only.variance_lag = 0;
  mean_error_only.tempering = false;
  neither.variance_lag = 0;
  neither.tempering = false;
  const PointConsistency p = RunPlanar(FilterKind::kParticle, {}, 100, 5, both);
  EXPECT_EQ(p.nees.verdict, Verdict::kConsistent) << "ANEES " << p.nees.mean_per_dof;
  EXPECT_GE(p.steps.fraction, 0.85);
  const PointConsistency t = RunPlanar(FilterKind::kParticle, {}, 100, 5, tempering_only);
  const PointConsistency m = RunPlanar(FilterKind::kParticle, {}, 100, 5, mean_error_only);
  const PointConsistency o = RunPlanar(FilterKind::kParticle, {}, 100, 5, neither);
  // The mean's Monte Carlo error adds to the spread on top of tempering: ANEES falls, and no
  // more steps fall outside (at N = 300 over 100 trials the two fractions may tie).
  EXPECT_LT(p.nees.mean_per_dof, t.nees.mean_per_dof);
  EXPECT_LE(t.steps.fraction, p.steps.fraction);
  EXPECT_LT(m.steps.fraction, t.steps.fraction);
  std::printf("  steps inside: both %.3f, tempering %.3f, mean error %.3f, neither %.3f; ANEES %.3f / %.3f / %.3f / %.3f (%llu steps)\n",
              p.steps.fraction, t.steps.fraction, m.steps.fraction, o.steps.fraction,
              p.nees.mean_per_dof, t.nees.mean_per_dof, m.nees.mean_per_dof, o.nees.mean_per_dof, static_cast<unsigned long long>(p.steps.steps));
  EXPECT_LT(o.steps.fraction, 0.6);
  EXPECT_GT(o.nees.mean_per_dof, p.nees.mean_per_dof + 0.1);
}

}  // namespace
}  // namespace mcb
