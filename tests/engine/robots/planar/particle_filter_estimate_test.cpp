// Asking the particle filter for its estimate changes nothing: spread recovery scatters around
// an anchor the filter fixes itself at the end of each update, not around the last estimate a
// caller happened to ask for.
#include <gtest/gtest.h>

#include <vector>

#include "mcb/robots/planar/particle_filter.h"

namespace mcb {
namespace {

struct RunResult {
  std::vector<double> x, y, heading;
  int recoveries = 0;
};

// A robot driving along x, ranging a beacon on the x axis; at step 20 one sighting is far off,
// so that every particle looks collapsed and spread recovery acts.
RunResult RunFilter(bool ask_every_step) {
  ParticleFilterParams p;
  p.particles = 200;
  p.motion.type = MotionModelType::kOdometry;
  p.sensor.sigma_grows_with_range = false;
  p.sensor.loglik_floor = -1e9;
  p.sensor.max_range_m = 1000.0;
  p.recovery.type = RecoveryType::kSpread;
  BeaconMap map;
  map.beacons.push_back({0, {100.0, 0.0, 0.0}, Eigen::Matrix3d::Zero()});
  PlanarParticleFilter pf(p, map, Pose2{}, MakeFreeSpace(nullptr, map, 1.0));
  Rng init = MakeStream(5, 0, Purpose::kInit);
  Rng rng = MakeStream(5, 0, Purpose::kFilter);
  pf.InitAroundPose(Pose2{}, init);
  RunResult out;
  PlanarStep prev;
  for (int k = 0; k < 40; ++k) {
    PlanarStep cur;
    cur.time_s = k * 0.1;
    cur.odom = {k * 0.2, 0.0, 0.0};
    if (k > 0) pf.Predict(prev, cur, rng);
    const double range = k == 20 ? 40.0 : 100.0 - k * 0.2;
    const BeaconSighting s{0, range, 0.0, 0.0};
    out.recoveries += pf.Update(&s, 1, rng).recovered ? 1 : 0;
    if (ask_every_step) {
      pf.Estimate();
      pf.Estimate();
    }
    prev = cur;
  }
  const PlanarParticles& ps = pf.particles();
  for (Eigen::Index i = 0; i < ps.size(); ++i) {
    out.x.push_back(ps.x_m[i]);
    out.y.push_back(ps.y_m[i]);
    out.heading.push_back(ps.heading_rad[i]);
  }
  return out;
}

TEST(ParticleFilterEstimate, SpreadRecoveryDoesNotDependOnHowOftenTheEstimateIsAsked) {
  const RunResult asked = RunFilter(true);
  const RunResult never = RunFilter(false);
  EXPECT_GE(asked.recoveries, 1);
  EXPECT_EQ(asked.recoveries, never.recoveries);
  EXPECT_EQ(asked.x, never.x);
  EXPECT_EQ(asked.y, never.y);
  EXPECT_EQ(asked.heading, never.heading);
}

}  // namespace
}  // namespace mcb
