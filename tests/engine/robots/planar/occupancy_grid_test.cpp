#include "mcb/robots/planar/occupancy_grid.h"
#include "mcb/robots/planar/occupancy_grid_reader.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "mcb/core/data_root.h"
#include "mcb/robots/planar/planar_log_reader.h"
#include "mcb/robots/planar/grid_alignment.h"

namespace mcb {
namespace {

namespace fs = std::filesystem;

// Writes a small map: 4 x 3 pixels, values chosen around the thresholds.
fs::path WriteMap(const std::string& name, const std::string& pixels, const std::string& yaml_extra = "") {
  const fs::path dir = fs::path(MCB_BINARY_DIR) / "occupancy_grid_test" / name;
  fs::create_directories(dir);
  std::ofstream(dir / "m.pgm", std::ios::binary) << "P5\n# test\n4 3\n255\n" << pixels;
  std::ofstream(dir / "m.yaml") << "image: m.pgm\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\n"
                                << "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n" << yaml_extra;
  return dir / "m.yaml";
}

TEST(OccupancyGrid, ClassifiesCellsByTheMapServerThresholds) {
  // Top row (largest y) first: 254 free, 0 occupied, 205 unknown; p = (255 - v) / 255.
  std::string px(12, static_cast<char>(205));
  px[0] = static_cast<char>(254);  // top-left: free
  px[3] = static_cast<char>(0);    // top-right: occupied
  px[8] = static_cast<char>(254);  // bottom-left: free
  px[9] = static_cast<char>(206);  // p = 0.192 < 0.196: free
  px[10] = static_cast<char>(204); // p = 0.2: unknown
  auto grid = ReadOccupancyGrid(WriteMap("classes", px), "m.yaml");
  ASSERT_TRUE(grid.ok()) << Describe(grid.error());
  // Cell (col, row-from-bottom) covers x in [-1 + 0.5 col, ...), y in [2 + 0.5 row, ...).
  EXPECT_TRUE(grid->IsFree(-0.9, 3.1));                                  // top-left
  EXPECT_EQ(grid->At(0.9, 3.4), OccupancyGrid::Cell::kOccupied);         // top-right
  EXPECT_TRUE(grid->IsFree(-0.75, 2.25));                                // bottom-left
  EXPECT_TRUE(grid->IsFree(-0.25, 2.25));
  EXPECT_EQ(grid->At(0.25, 2.25), OccupancyGrid::Cell::kUnknown);
  EXPECT_EQ(grid->At(-1.01, 2.25), OccupancyGrid::Cell::kUnknown);      // outside
  EXPECT_EQ(grid->free_cells().size(), 3u);
  EXPECT_DOUBLE_EQ(grid->free_area_m2(), 0.75);
}

TEST(OccupancyGrid, SampleFreeReturnsOnlyFreeCellsAndCoversThemAll) {
  std::string px(12, static_cast<char>(0));
  px[1] = px[6] = px[11] = static_cast<char>(254);
  auto grid = ReadOccupancyGrid(WriteMap("sample", px), "m.yaml");
  ASSERT_TRUE(grid.ok()) << Describe(grid.error());
  for (const Pose2& place : {Pose2{}, Pose2{3.0, -1.0, 0.7}}) {
    const OccupancyGrid g = grid->Placed(place);
    Rng rng = MakeStream(1, 2, Purpose::kInit);
    int hits[3] = {0, 0, 0};
    for (int i = 0; i < 3000; ++i) {
      const auto [x, y] = g.SampleFree(rng);
      ASSERT_TRUE(g.IsFree(x, y)) << x << " " << y;
      for (int c = 0; c < 3; ++c) {
        const auto [cx, cy] = g.CellCentre(g.free_cells()[static_cast<std::size_t>(c)]);
        hits[c] += std::hypot(x - cx, y - cy) < 0.36;
      }
    }
    // Uniform over 3 equal cells: 1000 each, binomial sd ~26; 6 sd.
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(hits[c], 1000, 160);
  }
}

TEST(OccupancyGrid, BadFilesNameTheProblem) {
  auto truncated = ReadOccupancyGrid(WriteMap("trunc", std::string(5, 'x')), "m.yaml");
  ASSERT_FALSE(truncated.ok());
  EXPECT_NE(truncated.error().message.find("truncated"), std::string::npos);
  const fs::path dir = fs::path(MCB_BINARY_DIR) / "occupancy_grid_test" / "yaml";
  fs::create_directories(dir);
  std::ofstream(dir / "a.yaml") << "image: m.pgm\nresolution: abc\norigin: [0, 0, 0]\n"
                                   "occupied_thresh: 0.65\nfree_thresh: 0.2\n";
  auto bad = ReadOccupancyGrid(dir / "a.yaml", "a.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().where, "a.yaml:2");
  std::ofstream(dir / "b.yaml") << "image: ../../m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n"
                                   "occupied_thresh: 0.65\nfree_thresh: 0.2\n";
  auto escape = ReadOccupancyGrid(dir / "b.yaml", "b.yaml");
  ASSERT_FALSE(escape.ok());
  EXPECT_EQ(escape.error().where, "b.yaml:1");
}

TEST(OccupancyGrid, ImageSymlinkLeavingTheDataRootIsRefusedWhetherOrNotItsTargetExists) {
  // The reader rejected ".." and absolute image paths but followed a symlink out of the root
  // (and said "cannot open image /abs/path" for a missing target, "not a PGM" for a present one).
  const fs::path base = fs::path(MCB_BINARY_DIR) / "occupancy_grid_test" / "symlink";
  fs::remove_all(base);
  const fs::path root_dir = base / "root", outside = base / "outside";
  fs::create_directories(root_dir / "maps");
  fs::create_directories(outside);
  std::string px(12, static_cast<char>(254));
  std::ofstream(outside / "secret.pgm", std::ios::binary) << "P5\n4 3\n255\n" << px;
  fs::create_symlink(outside / "secret.pgm", root_dir / "maps" / "present.pgm");
  fs::create_symlink(outside / "missing.pgm", root_dir / "maps" / "absent.pgm");
  fs::create_directory_symlink(outside, root_dir / "maps" / "out");
  const DataRoot root(root_dir);
  std::vector<std::string> messages;
  for (const char* image : {"present.pgm", "absent.pgm", "out/secret.pgm", "out/missing.pgm"}) {
    std::ofstream(root_dir / "maps" / "m.yaml") << "image: " << image << "\nresolution: 0.5\norigin: [0, 0, 0]\n"
                                                << "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    auto grid = ReadOccupancyGrid(root_dir / "maps" / "m.yaml", "maps/m.yaml", root);
    ASSERT_FALSE(grid.ok()) << image;
    EXPECT_EQ(grid.error().where, "maps/m.yaml:1");
    EXPECT_NE(grid.error().message.find("leaves the data root"), std::string::npos) << grid.error().message;
    EXPECT_EQ(grid.error().message.find(base.string()), std::string::npos) << grid.error().message;
    std::string m = grid.error().message;
    m.erase(0, m.find("' "));  // the rest does not depend on the image path
    messages.push_back(m);
  }
  for (const auto& m : messages) EXPECT_EQ(m, messages[0]);
  // Inside the root, a symlinked image is fine.
  std::ofstream(root_dir / "maps" / "real.pgm", std::ios::binary) << "P5\n4 3\n255\n" << px;
  fs::create_symlink("real.pgm", root_dir / "maps" / "alias.pgm");
  std::ofstream(root_dir / "maps" / "m.yaml") << "image: alias.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n"
                                              << "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  EXPECT_TRUE(ReadOccupancyGrid(root_dir / "maps" / "m.yaml", "maps/m.yaml", root).ok());
}

TEST(OccupancyGrid, MissingImageIsNamedWithoutAnAbsolutePath) {
  const fs::path dir = fs::path(MCB_BINARY_DIR) / "occupancy_grid_test" / "noimage";
  fs::create_directories(dir);
  std::ofstream(dir / "m.yaml") << "image: none.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n"
                                << "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  auto grid = ReadOccupancyGrid(dir / "m.yaml", "m.yaml");
  ASSERT_FALSE(grid.ok());
  EXPECT_NE(grid.error().message.find("none.pgm"), std::string::npos) << grid.error().message;
  EXPECT_EQ(grid.error().message.find(MCB_BINARY_DIR), std::string::npos) << grid.error().message;
  auto missing_yaml = ReadOccupancyGrid(dir / "nothing.yaml", "nothing.yaml");
  ASSERT_FALSE(missing_yaml.ok());
  EXPECT_EQ(missing_yaml.error().message.find(MCB_BINARY_DIR), std::string::npos);
}

TEST(GridAlignment, PlacesTheLabMapUnderTheRecordedPath) {
  auto root = DataRoot::Find("");
  ASSERT_TRUE(root.ok());
  auto grid = ReadOccupancyGrid(*root->ResolveFile("enmt482/lab-map/map.yaml", "t"), "map.yaml");
  ASSERT_TRUE(grid.ok()) << Describe(grid.error());
  auto run = ReadPlanarLog(*root->ResolveFile("enmt482/planar/data.csv", "t"), "data.csv");
  ASSERT_TRUE(run.ok());
  const GridAlignment a = AlignGridToPath(*grid, *run);
  std::printf("lab map placed at x %.3f m, y %.3f m, heading %.4f rad: %.1f%% of the reference "
              "path on free cells (coarse score %.1f%%, runner-up heading %.1f%%), %zu points\n",
              a.grid_in_map.x_m, a.grid_in_map.y_m, a.grid_in_map.heading_rad,
              100 * a.free_fraction, 100 * a.coarse_score, 100 * a.runner_up_fraction, a.points);
  EXPECT_GT(a.free_fraction, 0.9);
  // The loop fits the lab map distinctly better at one heading than at any other (> 20 deg away).
  EXPECT_LT(a.runner_up_fraction, a.coarse_score - 0.02);
  // Placed, the start of the run is in free space.
  const OccupancyGrid placed = grid->Placed(a.grid_in_map);
  EXPECT_TRUE(placed.IsFree(run->steps[0].reference.x_m, run->steps[0].reference.y_m));
  // The coarse vote adds a point's votes a row at a time; the placement is the one the plain
  // per-cell, per-point vote found (these bits), so lab results did not change.
  EXPECT_EQ(a.grid_in_map.x_m, -0x1.d267c718438d8p-2);
  EXPECT_EQ(a.grid_in_map.y_m, -0x1.95d8ec2a5949dp-1);
  EXPECT_EQ(a.grid_in_map.heading_rad, 0x1.cf8f38123ece4p+0);
}

}  // namespace
}  // namespace mcb
