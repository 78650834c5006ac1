// The simulated laser through the plugin ABI (v2): a plugin on a source with a laser is given the
// beams at creation and, at the laser's rate, exactly the scans the simulator takes (the good
// test plugin's scan-echo sums what it is given); on a source without one it is given none.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mcb/plugin/plugin_library.h"
#include "mcb/robots/planar/laser_simulator.h"
#include "mcb/stats/step_record.h"
#include "robots/planar/planar_source_builder.h"
#include "support/plan_fixture.h"

namespace mcb {
namespace {

struct LaserRecords : StepSink {
  std::vector<StepRecord> steps;
  void OnStep(const StepRecord& r) override { steps.push_back(r); }
};

class PluginLaser : public testing::PlanFixture {
 protected:
  void SetUp() override {
    PlanFixture::SetUp();
    auto loaded = LoadPluginDirs({std::filesystem::path(MCB_TEST_PLUGIN_DIR) / "good"});
    ASSERT_TRUE(loaded.ok()) << Describe(loaded.error());
    plugins_ = *loaded;
    for (FilterInfo& info : FilterInfos(plugins_)) ASSERT_FALSE(registry_.Add(std::move(info)));
  }

  // Plans SCENARIO with scan-echo and runs trial 0 of seed 16 with its steps recorded; the
  // point's resolved scenario in *scenario.
  std::vector<StepRecord> RunScanEcho(const std::string& scenario, nlohmann::json* resolved) {
    const nlohmann::json spec = {{"version", 1}, {"name", "scan-echo"}, {"scenario", scenario},
                                 {"filter", {{"type", "scan-echo"}}}, {"trials", 1}, {"seed", 16}};
    auto plan = PlanJob(spec.dump(), *data_, *catalog_, {}, testing::TestDataCache(), &registry_);
    EXPECT_TRUE(plan.ok()) << Describe(plan.error());
    if (!plan.ok()) return {};
    *resolved = nlohmann::json::parse(plan->points.at(0).scenario_json);
    LaserRecords records;
    const TrialOutcome outcome = plan->points[0].runner->Run(TrialContext{16, 0}, &records);
    EXPECT_FALSE(outcome.error) << outcome.error_message;
    return records.steps;
  }

  std::vector<LoadedPlugin> plugins_;
  FilterRegistry registry_ = FilterRegistry::BuiltIn();
};

TEST_F(PluginLaser, OnLabLaserAPluginGetsTheBeamsAndTheSimulatorsScansAtTheLasersRate) {
  nlohmann::json scenario;
  const std::vector<StepRecord> steps = RunScanEcho("lab-laser", &scenario);
  ASSERT_FALSE(steps.empty());
  // The same source, built again: its laser and its run for (16, 0) are what the trial used.
  auto source = BuildPlanarSource(scenario, testing::TestBuildContext());
  ASSERT_TRUE(source.ok()) << Describe(source.error());
  const LaserSimulator* laser = (*source)->laser();
  ASSERT_NE(laser, nullptr);
  const auto run = (*source)->Generate(16, 0);
  ASSERT_EQ(run->steps.size(), steps.size());

  const LaserParams& lp = laser->params();
  double geometry = lp.rate_hz;
  for (double a : laser->beam_angles_rad()) geometry += a * lp.max_range_m;
  std::vector<double> ranges(laser->beam_angles_rad().size());
  double last_scan = -1.0;
  int scans = 0, returns_total = 0;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const StepRecord& r = steps[k];
    EXPECT_EQ(r.ess, geometry) << "step " << k << ": the beams, max range and rate at creation";
    const double scan = std::max(0.0, std::floor(run->steps[k].time_s * lp.rate_hz));
    if (k > 0 && scan == last_scan) {
      EXPECT_TRUE(std::isnan(r.nis)) << "step " << k << " has no scan but the plugin got one";
      continue;
    }
    last_scan = scan;
    ++scans;
    laser->Scan(run->steps[k].reference, 16, 0, static_cast<std::uint32_t>(scan), ranges);
    double sum = 0.0;
    int returns = 0;
    for (double z : ranges) {
      sum += z;
      returns += z < lp.max_range_m;
    }
    ASSERT_EQ(r.nis, sum) << "step " << k << ": the plugin's scan is not the simulator's";
    ASSERT_EQ(r.measurements_used, returns) << "step " << k;
    returns_total += returns;
  }
  // lab-laser: 5 Hz over the recorded path's ~9 minutes, most beams hitting a wall.
  EXPECT_GT(scans, 2000);
  EXPECT_GT(returns_total, scans * static_cast<int>(ranges.size()) / 2);
}

TEST_F(PluginLaser, OnASourceWithoutALaserAPluginGetsNoBeamsAndNoScans) {
  nlohmann::json scenario;
  const std::vector<StepRecord> steps = RunScanEcho("lab-sim", &scenario);
  ASSERT_FALSE(steps.empty());
  for (const StepRecord& r : steps) {
    ASSERT_EQ(r.ess, 0.0) << "step " << r.step << ": beams or a rate without a laser";
    ASSERT_TRUE(std::isnan(r.nis)) << "step " << r.step << ": a scan without a laser";
  }
}

}  // namespace
}  // namespace mcb
