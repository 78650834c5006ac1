// The likelihood-field laser model: the distance field and the table in a small synthetic grid,
// nav2's beam subsampling, the kernel's variants, and the known case on the real lab map (a
// particle at the true pose scores higher than displaced ones, with the simulated laser's scans).
#include "mcb/robots/planar/likelihood_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <vector>

#include "mcb/core/random.h"
#include "mcb/robots/planar/laser_simulator.h"
#include "mcb/robots/planar/planar_source.h"
#include "robots/planar/planar_source_builder.h"
#include "robots/planar/simd_kernels.h"
#include "support/build_context.h"

namespace mcb {
namespace {

// A 40 x 20 grid of 0.1 m cells at the origin with one occupied column, 30 (x in [3.0, 3.1)).
OccupancyGrid Wall() {
  const int w = 40, h = 20;
  std::vector<OccupancyGrid::Cell> cells(w * h, OccupancyGrid::Cell::kFree);
  for (int r = 0; r < h; ++r) cells[r * w + 30] = OccupancyGrid::Cell::kOccupied;
  return OccupancyGrid(w, h, 0.1, 0.0, 0.0, std::move(cells));
}

double Gauss(double d, double s) {
  return std::exp(-0.5 * d * d / (s * s)) / (s * std::sqrt(2.0 * std::numbers::pi));
}

TEST(DistanceField, IsTheEuclideanDistanceBetweenCellCentresToTheNearestOccupiedCell) {
  const DistanceField f(Wall());
  EXPECT_DOUBLE_EQ(f.At(3.05, 0.55), 0.0);        // on the wall
  EXPECT_NEAR(f.At(1.05, 0.55), 2.0, 1e-12);      // column 10: 20 cells away
  EXPECT_NEAR(f.At(3.95, 1.95), 0.9, 1e-12);      // column 39: 9 cells away
  EXPECT_LT(f.At(-0.01, 0.5), 0.0);               // outside the grid
  // Placed in the map frame (rotated by 90 degrees and moved), the field moves with the grid.
  const Pose2 placement{5.0, -2.0, 0.5 * std::numbers::pi};
  const DistanceField placed(Wall().Placed(placement));
  const Pose2 p = Compose(placement, Pose2{1.05, 0.55, 0.0});
  EXPECT_NEAR(placed.At(p.x_m, p.y_m), 2.0, 1e-9);
}

TEST(LikelihoodField, TableIsTheHitGaussianPlusTheRandomTermAndOutsideOnlyTheRandomTerm) {
  LikelihoodFieldParams prm;  // nav2's defaults: z_hit 0.5, z_rand 0.5, sigma 0.2 m
  const LikelihoodField field(std::make_shared<const DistanceField>(Wall()), prm, 3.5);
  EXPECT_NEAR(field.LogLikelihoodAt(3.05, 0.55), std::log(0.5 * Gauss(0.0, 0.2) + 0.5 / 3.5), 1e-12);
  EXPECT_NEAR(field.LogLikelihoodAt(2.75, 0.55), std::log(0.5 * Gauss(0.3, 0.2) + 0.5 / 3.5), 1e-12);
  EXPECT_NEAR(field.LogLikelihoodAt(-1.0, 0.55), std::log(0.5 / 3.5), 1e-12);
  // Closer to the wall is more likely.
  EXPECT_GT(field.LogLikelihoodAt(2.95, 0.55), field.LogLikelihoodAt(2.85, 0.55));
}

TEST(LikelihoodField, SubsamplesBeamsAsNav2Does) {
  LikelihoodFieldParams prm;
  const auto dist = std::make_shared<const DistanceField>(Wall());
  const LikelihoodField f60(dist, prm, 3.5);
  const std::vector<int> used = f60.BeamsUsed(360);  // step (360 - 1) / (60 - 1) = 6
  ASSERT_EQ(used.size(), 60u);
  EXPECT_EQ(used.front(), 0);
  EXPECT_EQ(used[1], 6);
  EXPECT_EQ(used.back(), 354);
  EXPECT_EQ(f60.BeamsUsed(40).size(), 40u);  // fewer beams than max_beams: all
  prm.max_beams = 7;
  const std::vector<int> seven = LikelihoodField(dist, prm, 3.5).BeamsUsed(100);  // step 16
  EXPECT_EQ(seven, (std::vector<int>{0, 16, 32, 48, 64, 80, 96}));
}

// Particles: column 0 at `truth`, then displaced copies.
PlanarParticles AroundPose(const Pose2& truth, Eigen::ArrayXd* c, Eigen::ArrayXd* s) {
  const std::vector<Pose2> offsets = {{0, 0, 0},     {0.15, 0, 0}, {-0.15, 0, 0}, {0, 0.15, 0},
                                      {0, -0.15, 0}, {0, 0, 0.1},  {0, 0, -0.1},  {0.3, 0.3, 0.2}};
  PlanarParticles p;
  p.Resize(static_cast<Eigen::Index>(offsets.size()));
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    p.x_m[k] = truth.x_m + offsets[i].x_m;
    p.y_m[k] = truth.y_m + offsets[i].y_m;
    p.heading_rad[k] = truth.heading_rad + offsets[i].heading_rad;
  }
  p.log_weight.setZero();
  *c = p.heading_rad.cos();
  *s = p.heading_rad.sin();
  return p;
}

TEST(LikelihoodField, WeighScanAddsTheUsedBeamsTableValuesAndSkipsMaxRangeReadings) {
  LikelihoodFieldParams prm;
  prm.max_beams = 3;
  const LikelihoodField field(std::make_shared<const DistanceField>(Wall()), prm, 3.5);
  // One particle at (1.05, 0.55) heading +x; beams at 0, +90 and 180 degrees.
  PlanarParticles p;
  p.Resize(1);
  p.x_m[0] = 1.05;
  p.y_m[0] = 0.55;
  p.heading_rad[0] = 0.0;
  p.log_weight[0] = -1.0;
  const Eigen::ArrayXd c = p.heading_rad.cos(), s = p.heading_rad.sin();
  const std::vector<double> angles = {0.0, 0.5 * std::numbers::pi, std::numbers::pi};
  const std::vector<double> ranges = {1.95, 3.5, 0.5};  // the wall; no return; a free cell
  LaserScratch scratch;
  Eigen::ArrayXd step(1);
  step[0] = 2.0;
  const int used = field.WeighScan({ranges.data(), angles, 3.5}, c, s, p, step, false, scratch);
  EXPECT_EQ(used, 2);
  const double want = field.LogLikelihoodAt(3.0 + 1e-9, 0.55) + field.LogLikelihoodAt(0.55, 0.55);
  EXPECT_NEAR(p.log_weight[0], -1.0 + want, 1e-12);
  EXPECT_NEAR(step[0], 2.0 + want, 1e-12);
  // first = true sets the step's sum instead of adding to it.
  EXPECT_EQ(field.WeighScan({ranges.data(), angles, 3.5}, c, s, p, step, true, scratch), 2);
  EXPECT_NEAR(step[0], want, 1e-12);
}

TEST(LikelihoodField, KernelVariantsAgreeBitForBitInsideOutsideAndOnNaN) {
  const int w = 13, h = 7;
  std::vector<double> table(static_cast<std::size_t>((w + 2) * (h + 2)));
  for (std::size_t i = 0; i < table.size(); ++i) table[i] = -0.01 * static_cast<double>(i);
  Rng rng = MakeStream(5, 0, Purpose::kFilter);
  const std::size_t n = 37;  // not a multiple of a vector width
  std::vector<double> gx(n), gy(n), gc(n), gs(n);
  for (std::size_t i = 0; i < n; ++i) {
    gx[i] = rng.Uniform(-3.0, w + 3.0);
    gy[i] = rng.Uniform(-3.0, h + 3.0);
    const double a = rng.Uniform(-3.0, 3.0);
    gc[i] = std::cos(a);
    gs[i] = std::sin(a);
  }
  gx[3] = std::nan("");
  simd::BeamTerms b;
  b.lx = 2.5;
  b.ly = -1.25;
  b.width = w;
  b.height = h;
  std::vector<double> want(n, 1.0);
  simd::AddBeamLogLikBaseline(b, gx.data(), gy.data(), gc.data(), gs.data(), table.data(), want.data(), false, n);
  // The baseline against the rule itself.
  for (std::size_t i = 0; i < n; ++i) {
    double cx = std::floor(gx[i] + gc[i] * b.lx - gs[i] * b.ly);
    double cy = std::floor(gy[i] + gs[i] * b.lx + gc[i] * b.ly);
    cx = std::isnan(cx) ? -1.0 : std::clamp(cx, -1.0, static_cast<double>(w));
    cy = std::isnan(cy) ? -1.0 : std::clamp(cy, -1.0, static_cast<double>(h));
    const auto k = static_cast<std::size_t>((cy + 1) * (w + 2) + (cx + 1));
    EXPECT_EQ(want[i], 1.0 + table[k]) << i;
  }
  auto run = [&](auto* fn, bool first) {
    std::vector<double> out(n, 1.0);
    fn(b, gx.data(), gy.data(), gc.data(), gs.data(), table.data(), out.data(), first, n);
    return out;
  };
#if MCB_HAVE_AVX2_VARIANTS
  if (__builtin_cpu_supports("avx2")) {
    EXPECT_EQ(run(simd::AddBeamLogLikAvx2, false), want);
    EXPECT_EQ(run(simd::AddBeamLogLikAvx2, true), run(simd::AddBeamLogLikBaseline, true));
  }
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw")) {
    EXPECT_EQ(run(simd::AddBeamLogLikAvx512, false), want);
    EXPECT_EQ(run(simd::AddBeamLogLikAvx512, true), run(simd::AddBeamLogLikBaseline, true));
  }
#endif
}

// The known case on the real lab map: the bundled lab-laser's source (the aligned lab map, the
// simulated 360-beam laser), scans from the truth of a simulated run every 97 steps, weighed for
// a particle at the true pose and for displaced ones (0.15 m along x or y, 0.1 rad, and all
// three). Returns each particle's log-likelihood summed over the scans, and counts the scans on
// which the true pose scored highest.
struct LabScans {
  Eigen::ArrayXd total;
  int scans = 0, true_pose_best = 0;
};

LabScans ScoreLabScans(const nlohmann::json& laser_json) {
  auto scenario = nlohmann::json::parse(R"({"robot": "planar", "source": {"type": "simulated",
      "path": "enmt482/planar/data.csv", "beacons": "enmt482/planar/beacon_map.csv",
      "map": "enmt482/lab-map/map.yaml"}})");
  scenario["source"]["laser"] = laser_json;
  auto source = BuildPlanarSource(scenario, testing::TestBuildContext());
  EXPECT_TRUE(source.ok()) << Describe(source.error());
  LabScans out;
  if (!source.ok()) return out;
  const PlanarSource& src = **source;
  EXPECT_NE(src.distance_field(), nullptr);
  const LaserSimulator& laser = *src.laser();
  const LikelihoodField field(src.distance_field(), LikelihoodFieldParams{}, laser.params().max_range_m);
  const auto run = src.Generate(16, 0);
  std::vector<double> ranges(laser.beam_angles_rad().size());
  LaserScratch scratch;
  for (std::size_t k = 0; k < run->steps.size(); k += 97) {
    const Pose2 truth = run->steps[k].reference;
    laser.Scan(truth, 16, 0, static_cast<std::uint32_t>(k), ranges);
    Eigen::ArrayXd c, s;
    PlanarParticles p = AroundPose(truth, &c, &s);
    Eigen::ArrayXd step;
    const int used = field.WeighScan({ranges.data(), laser.beam_angles_rad(), laser.params().max_range_m},
                                     c, s, p, step, true, scratch);
    if (used == 0) continue;
    if (out.total.size() == 0) out.total.setZero(p.size());
    out.total += p.log_weight;
    ++out.scans;
    Eigen::Index best = 0;
    p.log_weight.maxCoeff(&best);
    out.true_pose_best += best == 0 && (p.log_weight.tail(p.size() - 1) < p.log_weight[0]).all();
  }
  return out;
}

TEST(LikelihoodField, OnTheLabMapTheTruePoseScoresHigherThanDisplacedOnes) {
  // Over the run the true pose scores clearly highest, with noiseless beams and with the default,
  // noisy laser (short, max-range and random readings). A single scan may not rank it first:
  // along a corridor a shift changes little, and a shift into a thick wall puts end points inside
  // occupied cells (distance 0), which the likelihood field does not penalise (it ignores what a
  // beam passes through; Thrun section 6.4.3).
  const LabScans clean = ScoreLabScans({{"sigma_hit_m", 0.0}, {"z_short", 0.0}, {"z_max", 0.0}, {"z_rand", 0.0}});
  const LabScans noisy = ScoreLabScans(nlohmann::json::object());
  for (const LabScans* r : {&clean, &noisy}) {
    ASSERT_GT(r->scans, 30);
    for (Eigen::Index i = 1; i < r->total.size(); ++i)
      EXPECT_GT(r->total[0], r->total[i] + 10.0) << "displaced particle " << i << (r == &clean ? " (noiseless)" : " (noisy)");
    std::printf("true pose best on %d of %d scans; totals", r->true_pose_best, r->scans);
    for (Eigen::Index i = 0; i < r->total.size(); ++i) std::printf(" %.1f", r->total[i]);
    std::printf("\n");
  }
  EXPECT_GE(clean.true_pose_best, clean.scans * 9 / 10);
  EXPECT_GT(noisy.true_pose_best, noisy.scans / 2);
}

}  // namespace
}  // namespace mcb
