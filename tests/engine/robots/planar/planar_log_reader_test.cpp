#include "mcb/robots/planar/planar_log_reader.h"

#include <gtest/gtest.h>

#include "mcb/core/data_root.h"
#include "mcb/robots/planar/reference_cleaning.h"

namespace mcb {
namespace {

constexpr const char* kHeader =
    "time_ns,velocity_command,rotation_command,map_x,map_y,map_theta,odom_x,odom_y,odom_theta,"
    "beacon_id,beacon_x,beacon_y,beacon_theta\n";

TEST(PlanarLogReader, RowsWithTheSameTimeFormOneStep) {
  const std::string text = std::string(kHeader) +
                           "1000000000,0.1,0,0,0,0,0,0,0,1,1.0,0.5,0.1\n"
                           "1000000000,0.1,0,0,0,0,0,0,0,3,2.0,-0.5,0.2\n"
                           "1500000000,0.1,0,0.1,0,0,0.1,0,0,,,,\n"
                           "2000000000,0.1,0,0.2,0,0,0.2,0,0,2,1.5,0,0\n";
  auto run = ParsePlanarLogText(text, "t.csv");
  ASSERT_TRUE(run.ok()) << Describe(run.error());
  ASSERT_EQ(run->steps.size(), 3u);
  EXPECT_EQ(run->sightings.size(), 3u);
  EXPECT_EQ(run->steps[0].sighting_count, 2u);
  EXPECT_EQ(run->steps[1].sighting_count, 0u);
  EXPECT_EQ(run->steps[2].first_sighting, 2u);
  EXPECT_EQ(run->sightings[1].id, 3);
  EXPECT_DOUBLE_EQ(run->steps[1].time_s, 0.5);
  EXPECT_DOUBLE_EQ(run->steps[2].time_s, 1.0);
}

TEST(PlanarLogReader, NonNumberNamesFileLineAndColumn) {
  const std::string text = std::string(kHeader) + "1,0,0,0,0,0,0,0,0,,,,\n2,0,0,abc,0,0,0,0,0,,,,\n";
  auto run = ParsePlanarLogText(text, "bad.csv");
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.error().where, "bad.csv:3");
  EXPECT_NE(run.error().message.find("map_x"), std::string::npos) << run.error().message;
}

TEST(PlanarLogReader, MissingColumnIsNamed) {
  const std::string text =
      "time_ns,velocity_command,rotation_command,map_x,map_y,map_theta,odom_x,odom_y,"
      "beacon_id,beacon_x,beacon_y,beacon_theta\n1,0,0,0,0,0,0,0,,,,\n";
  auto run = ParsePlanarLogText(text, "m.csv");
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.error().where, "m.csv:1");
  EXPECT_NE(run.error().message.find("odom_theta"), std::string::npos) << run.error().message;
}

TEST(PlanarLogReader, WrongFieldCountNamesTheLine) {
  const std::string text = std::string(kHeader) + "1,0,0,0,0,0,0,0,0,,,,\n2,0,0,0,0,0,0,0,0,,,\n";
  auto run = ParsePlanarLogText(text, "f.csv");
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.error().where, "f.csv:3");
  EXPECT_NE(run.error().message.find("fields"), std::string::npos) << run.error().message;
}

TEST(PlanarLogReader, PartialSightingAndBackwardTimeAreRejected) {
  auto partial = ParsePlanarLogText(std::string(kHeader) + "1,0,0,0,0,0,0,0,0,2,1.0,,0\n", "p.csv");
  ASSERT_FALSE(partial.ok());
  EXPECT_EQ(partial.error().where, "p.csv:2");
  EXPECT_NE(partial.error().message.find("beacon_y"), std::string::npos);
  auto back = ParsePlanarLogText(
      std::string(kHeader) + "5,0,0,0,0,0,0,0,0,,,,\n4,0,0,0,0,0,0,0,0,,,,\n", "b.csv");
  ASSERT_FALSE(back.ok());
  EXPECT_EQ(back.error().where, "b.csv:3");
  auto differ = ParsePlanarLogText(
      std::string(kHeader) + "5,0,0,0,0,0,0,0,0,1,1,1,1\n5,0,0,0.5,0,0,0,0,0,2,1,1,1\n", "d.csv");
  ASSERT_FALSE(differ.ok());
  EXPECT_NE(differ.error().message.find("map_x"), std::string::npos);
}

TEST(PlanarLogReader, BundledRunHasItsStepsAndSightings) {
  auto root = DataRoot::Find("");
  ASSERT_TRUE(root.ok()) << Describe(root.error());
  auto file = root->ResolveFile("enmt482/planar/data.csv", "test");
  ASSERT_TRUE(file.ok()) << Describe(file.error());
  auto run = ReadPlanarLog(*file, "data.csv");
  ASSERT_TRUE(run.ok()) << Describe(run.error());
  EXPECT_EQ(run->steps.size(), 3511u);   // 3723 rows, 212 of them a second sighting
  EXPECT_EQ(run->sightings.size(), 1137u);
  // Odometry pose 0 sits on SLAM pose 0.
  EXPECT_NEAR(run->steps[0].odom.x_m, run->steps[0].reference.x_m, 1e-12);
  EXPECT_NEAR(run->steps[0].odom.y_m, run->steps[0].reference.y_m, 1e-12);
  EXPECT_NEAR(AngleDiff(run->steps[0].odom.heading_rad, run->steps[0].reference.heading_rad), 0.0,
              1e-12);
  std::cout << "reference cleaning on data.csv: " << run->reference_jumps_excluded
            << " steps excluded by the jump rule, " << run->reference_glitches_excluded
            << " by the glitch rule (" << run->reference_rule << ")\n";
  std::string excluded;
  for (std::size_t k = 0; k < run->steps.size(); ++k) {
    if (!run->steps[k].reference_valid &&
        (k == 0 || run->steps[k - 1].reference_valid)) excluded += " " + std::to_string(k) + "-";
    if (!run->steps[k].reference_valid &&
        (k + 1 == run->steps.size() || run->steps[k + 1].reference_valid)) excluded += std::to_string(k);
  }
  std::cout << "excluded stretches:" << excluded << "\n";
}

}  // namespace
}  // namespace mcb
