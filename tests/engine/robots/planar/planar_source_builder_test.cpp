#include "robots/planar/planar_source_builder.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "mcb/core/data_cache.h"
#include "mcb/core/data_root.h"
#include "mcb/robots/planar/occupancy_grid.h"

namespace mcb {
namespace {

using nlohmann::json;

class PlanarSourceBuilder : public ::testing::Test {
 protected:
  void SetUp() override {
    auto r = DataRoot::Find("");
    ASSERT_TRUE(r.ok()) << Describe(r.error());
    root_ = std::make_unique<DataRoot>(*r);
  }
  Expected<std::shared_ptr<const PlanarSource>> Build(const json& scenario) {
    return BuildPlanarSource(scenario, BuildContext{*root_, cache_});
  }
  static json Recorded() {
    return json::parse(R"({"robot": "planar", "source": {"type": "recorded",
      "run": "enmt482/planar/data.csv", "beacons": "enmt482/planar/beacon_map.csv"}})");
  }
  static json Simulated() {
    return json::parse(R"({"robot": "planar", "source": {"type": "simulated",
      "path": "enmt482/planar/data.csv", "beacons": "enmt482/planar/beacon_map.csv"}})");
  }
  std::unique_ptr<DataRoot> root_;
  DataCache cache_;
};

TEST_F(PlanarSourceBuilder, RecordedRunIsTheSameInEveryTrial) {
  auto src = Build(Recorded());
  ASSERT_TRUE(src.ok()) << Describe(src.error());
  const auto a = (*src)->Generate(1, 0), b = (*src)->Generate(1, 5);
  EXPECT_EQ(a->steps.size(), 3511u);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_EQ((*src)->beacons().beacons.size(), 16u);
  EXPECT_EQ((*src)->grid(), nullptr);
  EXPECT_TRUE((*src)->has_truth());
  EXPECT_LT(std::abs((*src)->camera_in_base().x_m), 0.3);
}

TEST_F(PlanarSourceBuilder, RecordedWithMapLoadsTheGrid) {
  json s = Recorded();
  s["source"]["map"] = "enmt482/lab-map/map.yaml";
  auto src = Build(s);
  ASSERT_TRUE(src.ok()) << Describe(src.error());
  ASSERT_NE((*src)->grid(), nullptr);
  EXPECT_EQ((*src)->grid()->width(), 800);
  EXPECT_EQ((*src)->grid()->height(), 544);
  // The grid is placed in the beacon map's frame: the run starts in free space.
  const auto run = (*src)->Generate(1, 0);
  EXPECT_TRUE((*src)->grid()->IsFree(run->steps[0].reference.x_m, run->steps[0].reference.y_m));
  json t = s;
  t["source"]["map_pose"] = {0.0, 0.0, 0.0};  // the grid's own frame: the start is not free
  auto unplaced = Build(t);
  ASSERT_TRUE(unplaced.ok()) << Describe(unplaced.error());
  EXPECT_FALSE((*unplaced)->grid()->IsFree(run->steps[0].reference.x_m, run->steps[0].reference.y_m));
}

TEST_F(PlanarSourceBuilder, KeepSightingsDropsAboutThatFractionPerTrial) {
  json s = Recorded();
  s["source"]["keep_sightings"] = 0.5;
  auto src = Build(s);
  ASSERT_TRUE(src.ok()) << Describe(src.error());
  const auto a = (*src)->Generate(3, 0), a2 = (*src)->Generate(3, 0), b = (*src)->Generate(3, 1);
  // 1137 sightings, binomial(0.5): sd ~ 17; 5 sd either side.
  EXPECT_NEAR(static_cast<double>(a->sightings.size()), 568.5, 85.0);
  EXPECT_EQ(a->sightings.size(), a2->sightings.size());
  EXPECT_NE(a->sightings.size() + 1000 * a->sightings[0].id,
            b->sightings.size() + 1000 * b->sightings[0].id);
  std::uint64_t total = 0;
  for (const auto& st : a->steps) total += st.sighting_count;
  EXPECT_EQ(total, a->sightings.size());
}

TEST_F(PlanarSourceBuilder, OdometryJumpShiftsOdometryFromItsStepOn) {
  json s = Recorded();
  s["events"] = json::parse(R"([{"type": "odometry_jump", "step": 1000, "dx_m": 2.0}])");
  auto src = Build(s);
  ASSERT_TRUE(src.ok()) << Describe(src.error());
  auto plain = Build(Recorded());
  const auto a = (*src)->Generate(1, 0), b = (*plain)->Generate(1, 0);
  EXPECT_DOUBLE_EQ(a->steps[999].odom.x_m, b->steps[999].odom.x_m);
  EXPECT_NEAR(a->steps[1000].odom.x_m - b->steps[1000].odom.x_m, 2.0, 1e-12);
  EXPECT_NEAR(a->steps[1000].odom.y_m, b->steps[1000].odom.y_m, 1e-12);
  EXPECT_DOUBLE_EQ(a->steps[2000].reference.x_m, b->steps[2000].reference.x_m);
}

TEST_F(PlanarSourceBuilder, RejectsUnknownFieldsWithTheirPointer) {
  json s = Recorded();
  s["source"]["beacon"] = "x";
  auto src = Build(s);
  ASSERT_FALSE(src.ok());
  EXPECT_EQ(src.error().where, "/scenario/source/beacon");
  json t = Recorded();
  t["event"] = json::array();
  EXPECT_EQ(Build(t).error().where, "/scenario/event");
  json u = Recorded();
  u["source"]["range_sigma_m"] = 0.1;  // a simulator field, not a recorded one
  EXPECT_EQ(Build(u).error().where, "/scenario/source/range_sigma_m");
}

TEST_F(PlanarSourceBuilder, RejectsPathsOutsideTheDataRoot) {
  json s = Recorded();
  s["source"]["run"] = "../../etc/passwd";
  auto src = Build(s);
  ASSERT_FALSE(src.ok());
  EXPECT_EQ(src.error().where, "/scenario/source/run");
  json t = Simulated();
  t["source"]["beacons"] = "/etc/passwd";
  EXPECT_EQ(Build(t).error().where, "/scenario/source/beacons");
  json u = Recorded();
  u["source"]["map"] = "enmt482/lab-map/none.yaml";
  EXPECT_EQ(Build(u).error().where, "/scenario/source/map");
}

TEST_F(PlanarSourceBuilder, RejectsBadEventsWithTheirPointer) {
  json s = Recorded();
  s["events"] = json::parse(R"([{"type": "kidnap", "step": 10}])");
  EXPECT_EQ(Build(s).error().where, "/scenario/events/0/type");
  json t = Simulated();
  t["events"] = json::parse(R"([{"type": "kidnap", "step": 10}, {"type": "kidnap", "step": 99999}])");
  EXPECT_EQ(Build(t).error().where, "/scenario/events/1/step");
  json u = Simulated();
  u["events"] = json::parse(R"([{"type": "odometry_jump", "step": 10, "dz_m": 1}])");
  EXPECT_EQ(Build(u).error().where, "/scenario/events/0/dz_m");
  json v = Recorded();
  v["robot"] = "rail";
  EXPECT_EQ(Build(v).error().where, "/scenario/robot");
  json w = Simulated();
  w["source"]["range_sigma_m"] = -1.0;
  EXPECT_EQ(Build(w).error().where, "/scenario/source/range_sigma_m");
}

}  // namespace
}  // namespace mcb
