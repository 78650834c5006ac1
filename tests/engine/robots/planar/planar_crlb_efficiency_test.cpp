// The particle filter's efficiency (position RMSE / the posterior Cramer-Rao bound,
// robots/planar/planar_crlb.h) on lab-sim improves as the particle count grows and reaches the
// EKF's or better. Paired over the same simulated worlds (common random numbers: trial k of every
// filter sees the same world and the same bound), fixed seed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <vector>

#include "mcb/core/data_cache.h"
#include "mcb/core/data_root.h"
#include "mcb/runner/trial.h"
#include "mcb/stats/summary.h"
#include "mcb/stats/trial_metrics.h"
#include "robots/planar/planar_point.h"
#include "runner/point_builder.h"

namespace mcb {
namespace {

// Eight worlds: the per-world efficiencies vary by about 0.5 between worlds, so the change with
// N is judged paired. With the calibrated default noise and regularisation even 30 particles do
// well (30 -> 1000: -0.52 [-1.11, 0.06], seed 18), so the few-particle filter has 10; the
// comparison with the EKF is on the paired mean (measured +0.01 at N = 1000) with a margin of 0.05.
constexpr int kTrials = 8;
constexpr double kEkfMargin = 0.05;

std::vector<double> Efficiencies(const nlohmann::json& filter) {
  auto root = DataRoot::Find("");
  EXPECT_TRUE(root.ok());
  DataCache cache;
  BuildContext ctx{*root, cache};
  const nlohmann::json scenario = {{"robot", "planar"},
                                   {"source",
                                    {{"type", "simulated"},
                                     {"path", "enmt482/planar/data.csv"},
                                     {"beacons", "enmt482/planar/beacon_map.csv"},
                                     {"map", "enmt482/lab-map/map.yaml"}}}};
  auto runner = BuildPlanarPoint(scenario, filter, ctx);
  EXPECT_TRUE(runner.ok()) << (runner.ok() ? "" : Describe(runner.error()));
  std::vector<double> out;
  if (!runner.ok()) return out;
  for (int t = 0; t < kTrials; ++t) {
    const TrialOutcome o = (*runner)->Run(TrialContext{18, static_cast<std::uint64_t>(t)}, nullptr);
    EXPECT_FALSE(o.error) << o.error_message;
    out.push_back(o.Get(Metric::kEfficiency));
  }
  std::printf("  %s: efficiency", filter.dump().c_str());
  for (double e : out) std::printf(" %.3f", e);
  std::printf("\n");
  return out;
}

Summary PairedDifference(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> d;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) d.push_back(a[i] - b[i]);
  return Summarize(d);
}

TEST(PlanarCrlbEfficiency, ParticleFilterApproachesTheEkfOrBetterAsNGrows) {
  const std::vector<double> few = Efficiencies({{"type", "particle"}, {"particles", 10}});
  const std::vector<double> many = Efficiencies({{"type", "particle"}, {"particles", 1000}});
  const std::vector<double> ekf = Efficiencies({{"type", "ekf"}});
  ASSERT_EQ(few.size(), static_cast<std::size_t>(kTrials));
  // A bound on the expected squared error: one trial beats it only by its own noise (about 0.16
  // relative, planar_crlb_test.cpp), the mean over the worlds not beyond a few percent of that.
  for (const auto* v : {&few, &many, &ekf}) {
    for (double e : *v) EXPECT_GT(e, 0.6);
    EXPECT_GT(Summarize(*v).mean, 0.9);
  }
  // More particles: lower efficiency on at least 7 of the 8 worlds, a sign test (one-sided
  // p = 9/256 = 0.035). Not the paired t-interval: a 10-particle filter can all but lose one
  // world (seed 18 trial 6: 6.4 against 1.2), and that one difference widens the interval past
  // 0 while the mean change is -1.15; and one world can be hard for every good filter while 10
  // particles get lucky (trial 1 since the simulator draws short sideways steps with their
  // direction: N = 1000 1.62, the EKF 1.51, N = 10 1.28).
  const Summary gain = PairedDifference(many, few);
  std::printf("  N=1000 - N=10: %.3f [%.3f, %.3f]\n", gain.mean, gain.ci95_lo, gain.ci95_hi);
  int lower = 0;
  for (int t = 0; t < kTrials; ++t)
    lower += many[static_cast<std::size_t>(t)] < few[static_cast<std::size_t>(t)] ? 1 : 0;
  EXPECT_GE(lower, kTrials - 1) << "N = 1000 below N = 10 on " << lower << " of " << kTrials << " worlds";
  EXPECT_LT(gain.mean, 0.0);
  // And with 1000 particles within kEkfMargin of the EKF's efficiency or better.
  const Summary vs_ekf = PairedDifference(many, ekf);
  std::printf("  N=1000 - EKF: %.3f [%.3f, %.3f]\n", vs_ekf.mean, vs_ekf.ci95_lo, vs_ekf.ci95_hi);
  EXPECT_LT(vs_ekf.mean, kEkfMargin);
}

}  // namespace
}  // namespace mcb
