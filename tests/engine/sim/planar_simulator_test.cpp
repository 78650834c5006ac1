#include "mcb/sim/planar_simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mcb/core/data_root.h"
#include "mcb/io/beacon_map_reader.h"
#include "mcb/io/planar_log_reader.h"
#include "mcb/models/camera_offset.h"
#include "mcb/models/planar_noise_fit.h"

namespace mcb {
namespace {

struct Bundled {
  PlanarRun run;
  BeaconMap map;
  Pose2 camera;
  PlanarNoiseFit fit;
};

const Bundled& LoadBundled() {
  static const Bundled b = [] {
    Bundled out;
    auto root = DataRoot::Find("");
    MCB_ASSERT(root.ok(), "data root");
    out.run = *ReadPlanarLog(*root->ResolveFile("enmt482/planar/data.csv", "t"), "data.csv");
    out.map = *ReadBeaconMap(*root->ResolveFile("enmt482/planar/beacon_map.csv", "t"), "beacon_map.csv");
    out.camera = EstimateCameraOffset(out.run, out.map).camera_in_base;
    out.fit = FitPlanarNoise(out.run, out.map, out.camera);
    return out;
  }();
  return b;
}

TEST(PlanarNoiseFit, BundledRunReport) {
  const Bundled& b = LoadBundled();
  std::printf("%s", b.fit.Describe().c_str());
  const PlanarNoiseModel& m = b.fit.model;
  EXPECT_GT(b.fit.odometry_windows, 2000u);
  EXPECT_LT(m.bearing_min_rad, 0.0);
  EXPECT_GT(m.bearing_max_rad, 0.0);
  EXPECT_LT(m.range_min_m, m.range_max_m);
}

}  // namespace
}  // namespace mcb
