// The lab grid's alignment through the on-disk cache: exact round trip, a hit returns what was
// stored, a corrupt or stale entry is recomputed (and repaired), and the key follows the inputs.
#include "mcb/robots/planar/grid_alignment_cache.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include "mcb/core/data_root.h"
#include "mcb/robots/planar/occupancy_grid_reader.h"
#include "mcb/robots/planar/planar_log_reader.h"

namespace mcb {
namespace {

namespace fs = std::filesystem;

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectSameBits(const GridAlignment& a, const GridAlignment& b) {
  EXPECT_TRUE(SameBits(a.grid_in_map.x_m, b.grid_in_map.x_m));
  EXPECT_TRUE(SameBits(a.grid_in_map.y_m, b.grid_in_map.y_m));
  EXPECT_TRUE(SameBits(a.grid_in_map.heading_rad, b.grid_in_map.heading_rad));
  EXPECT_TRUE(SameBits(a.free_fraction, b.free_fraction));
  EXPECT_TRUE(SameBits(a.runner_up_fraction, b.runner_up_fraction));
  EXPECT_TRUE(SameBits(a.coarse_score, b.coarse_score));
  EXPECT_EQ(a.points, b.points);
}

class GridAlignmentCacheTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto root = DataRoot::Find("");
    ASSERT_TRUE(root.ok()) << Describe(root.error());
    auto grid = ReadOccupancyGrid(*root->ResolveFile("enmt482/lab-map/map.yaml", "t"), "map.yaml");
    ASSERT_TRUE(grid.ok()) << Describe(grid.error());
    auto run = ReadPlanarLog(*root->ResolveFile("enmt482/planar/data.csv", "t"), "data.csv");
    ASSERT_TRUE(run.ok()) << Describe(run.error());
    grid_ = std::make_unique<OccupancyGrid>(std::move(*grid));
    run_ = std::make_unique<PlanarRun>(std::move(*run));
    fresh_ = std::make_unique<GridAlignment>(AlignGridToPath(*grid_, *run_));
  }
  static void TearDownTestSuite() {
    grid_.reset();
    run_.reset();
    fresh_.reset();
  }
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mcb_grid_alignment_cache_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::unique_ptr<OccupancyGrid> grid_;
  static std::unique_ptr<PlanarRun> run_;
  static std::unique_ptr<GridAlignment> fresh_;  // computed without a cache
  fs::path dir_;
};
std::unique_ptr<OccupancyGrid> GridAlignmentCacheTest::grid_;
std::unique_ptr<PlanarRun> GridAlignmentCacheTest::run_;
std::unique_ptr<GridAlignment> GridAlignmentCacheTest::fresh_;

TEST_F(GridAlignmentCacheTest, EncodingIsExact) {
  const auto back = DecodeGridAlignment(EncodeGridAlignment(*fresh_));
  ASSERT_TRUE(back.has_value());
  ExpectSameBits(*back, *fresh_);
  const std::string text = EncodeGridAlignment(*fresh_);
  EXPECT_FALSE(DecodeGridAlignment(text.substr(0, text.size() - 1)).has_value());
  EXPECT_FALSE(DecodeGridAlignment(text + "x").has_value());
  EXPECT_FALSE(DecodeGridAlignment("").has_value());
}

TEST_F(GridAlignmentCacheTest, MissStoresAndHitReturnsTheStoredAlignment) {
  const DiskCache cache(dir_);
  const std::string key = GridAlignmentKey(*grid_, *run_);
  EXPECT_FALSE(cache.Load("grid-alignment", key).has_value());
  ExpectSameBits(CachedAlignGridToPath(*grid_, *run_, cache), *fresh_);  // miss: computed
  ASSERT_TRUE(cache.Load("grid-alignment", key).has_value());
  ExpectSameBits(CachedAlignGridToPath(*grid_, *run_, cache), *fresh_);  // hit
  // A hit is read, not recomputed: an entry stored under the key is what comes back.
  GridAlignment marked = *fresh_;
  marked.grid_in_map.x_m += 1.0;
  ASSERT_TRUE(cache.Store("grid-alignment", key, EncodeGridAlignment(marked)));
  ExpectSameBits(CachedAlignGridToPath(*grid_, *run_, cache), marked);
}

TEST_F(GridAlignmentCacheTest, CorruptOrStaleEntryIsRecomputedAndRepaired) {
  const DiskCache cache(dir_);
  const std::string key = GridAlignmentKey(*grid_, *run_);
  CachedAlignGridToPath(*grid_, *run_, cache);
  const fs::path file = cache.EntryPath("grid-alignment", key);
  ASSERT_TRUE(fs::exists(file));
  std::string good;
  {
    std::ifstream in(file, std::ios::binary);
    good.assign(std::istreambuf_iterator<char>(in), {});
  }
  // Corrupt: a digit of the stored heading altered (the checksum no longer matches).
  std::string bad = good;
  const std::size_t at = bad.find("0x1.", bad.find("grid_in_map.heading_rad ")) + 4;
  ASSERT_LT(at, bad.size());
  bad[at] = bad[at] == '1' ? '2' : '1';
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bad;
  ExpectSameBits(CachedAlignGridToPath(*grid_, *run_, cache), *fresh_);
  auto repaired = cache.Load("grid-alignment", key);
  ASSERT_TRUE(repaired.has_value());
  ExpectSameBits(*DecodeGridAlignment(*repaired), *fresh_);
  // Stale: a well-formed entry of other inputs at this key's place.
  PlanarRun other = *run_;
  other.steps.resize(other.steps.size() / 2);
  const std::string other_key = GridAlignmentKey(*grid_, other);
  GridAlignment marked = *fresh_;
  marked.grid_in_map.y_m -= 2.0;
  ASSERT_TRUE(cache.Store("grid-alignment", other_key, EncodeGridAlignment(marked)));
  fs::copy_file(cache.EntryPath("grid-alignment", other_key), file,
                fs::copy_options::overwrite_existing);
  ExpectSameBits(CachedAlignGridToPath(*grid_, *run_, cache), *fresh_);
  // A payload that is not an alignment (checksum right) is recomputed too.
  ASSERT_TRUE(cache.Store("grid-alignment", key, "not an alignment\n"));
  ExpectSameBits(CachedAlignGridToPath(*grid_, *run_, cache), *fresh_);
  ExpectSameBits(*DecodeGridAlignment(*cache.Load("grid-alignment", key)), *fresh_);
}

TEST_F(GridAlignmentCacheTest, KeyFollowsEveryInput) {
  const std::string key = GridAlignmentKey(*grid_, *run_);
  EXPECT_EQ(GridAlignmentKey(*grid_, *run_), key);
  EXPECT_NE(key.find("v" + std::to_string(kGridAlignmentVersion)), std::string::npos);
  PlanarRun moved = *run_;
  for (auto& s : moved.steps) {
    if (!s.reference_valid) continue;
    s.reference.x_m = std::nextafter(s.reference.x_m, 1e9);  // one reference point, one ulp
    break;
  }
  EXPECT_NE(GridAlignmentKey(*grid_, moved), key);
  PlanarRun heading_only = *run_;  // the alignment does not read headings
  for (auto& s : heading_only.steps) s.reference.heading_rad += 0.1;
  EXPECT_EQ(GridAlignmentKey(*grid_, heading_only), key);
  std::vector<OccupancyGrid::Cell> cells = grid_->cells();
  cells[cells.size() / 2] = cells[cells.size() / 2] == OccupancyGrid::Cell::kFree
                                ? OccupancyGrid::Cell::kOccupied
                                : OccupancyGrid::Cell::kFree;
  const OccupancyGrid edited(grid_->width(), grid_->height(), grid_->resolution_m(),
                             grid_->origin_x_m(), grid_->origin_y_m(), cells);
  EXPECT_NE(GridAlignmentKey(edited, *run_), key);
  const OccupancyGrid shifted(grid_->width(), grid_->height(), grid_->resolution_m(),
                              grid_->origin_x_m() + 0.05, grid_->origin_y_m(), grid_->cells());
  EXPECT_NE(GridAlignmentKey(shifted, *run_), key);
  GridAlignmentOptions o;
  o.coarse_cell_m = 0.25;
  EXPECT_NE(GridAlignmentKey(*grid_, *run_, o), key);
}

}  // namespace
}  // namespace mcb
