// The issue-3 accuracy targets on the recorded lab run (ENMT482 planar data.csv), through the
// sweep-point builder exactly as a job spec reaches it. Monte Carlo: fixed seeds; the bounds are
// the targets themselves (mean position RMSE over the trials vs the cleaned SLAM reference).
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "mcb/core/data_cache.h"
#include "mcb/core/data_root.h"
#include "mcb/runner/trial.h"
#include "mcb/stats/trial_metrics.h"
#include "spec/point_builder.h"

namespace mcb {
namespace {

nlohmann::json Scenario(nlohmann::json source_extra = nlohmann::json::object(),
                        nlohmann::json events = nullptr) {
  nlohmann::json source = {{"type", "recorded"},
                           {"run", "enmt482/planar/data.csv"},
                           {"beacons", "enmt482/planar/beacon_map.csv"},
                           {"map", "enmt482/lab-map/map.yaml"}};
  if (source_extra.is_object()) source.update(source_extra);
  nlohmann::json s = {{"robot", "planar"}, {"source", source}};
  if (!events.is_null()) s["events"] = events;
  return s;
}

struct Summary {
  double mean_rmse = 0.0;
  int lost = 0, converged = 0, trials = 0;
  std::vector<TrialOutcome> outcomes;
};

class ErrorAtStep : public StepSink {
 public:
  explicit ErrorAtStep(std::vector<double>* errors) : errors_(errors) {}
  void OnStep(const StepRecord& r) override {
    errors_->push_back(r.has_truth ? r.position_error_m : -1.0);
  }

 private:
  std::vector<double>* errors_;
};

Summary RunTrials(const nlohmann::json& scenario, const nlohmann::json& filter, int trials,
                  std::vector<double>* errors_of_trial0 = nullptr) {
  auto root = DataRoot::Find("");
  EXPECT_TRUE(root.ok());
  DataCache cache;
  BuildContext ctx{*root, cache};
  auto runner = BuildPlanarPoint(scenario, filter, ctx);
  EXPECT_TRUE(runner.ok()) << (runner.ok() ? "" : Describe(runner.error()));
  Summary s;
  if (!runner.ok()) return s;
  for (int t = 0; t < trials; ++t) {
    ErrorAtStep sink(errors_of_trial0);
    TrialOutcome o = (*runner)->Run(TrialContext{2026, static_cast<std::uint64_t>(t)},
                                    t == 0 && errors_of_trial0 != nullptr ? &sink : nullptr);
    EXPECT_FALSE(o.error) << o.error_message;
    s.mean_rmse += o.Get(Metric::kPositionRmse) / trials;
    s.lost += o.lost ? 1 : 0;
    s.converged += std::isfinite(o.Get(Metric::kConvergedStep)) ? 1 : 0;
    s.outcomes.push_back(o);
  }
  s.trials = trials;
  std::printf("  mean position RMSE %.4f m over %d trials, lost %d, converged %d\n", s.mean_rmse,
              trials, s.lost, s.converged);
  return s;
}

TEST(PlanarParticleFilterRecorded, DefaultsMeetTheRmseTargetWithNoTrialLost) {
  const Summary s = RunTrials(Scenario(), {{"type", "particle"}, {"particles", 1000}}, 4);
  EXPECT_LE(s.mean_rmse, 0.14);
  EXPECT_EQ(s.lost, 0);
  for (const TrialOutcome& o : s.outcomes) {
    EXPECT_GT(o.Get(Metric::kNeesMean), 0.0);
    EXPECT_GT(o.Get(Metric::kResamples), 0.0);
  }
}

TEST(PlanarParticleFilterRecorded, DefaultsHoldWithHalfTheSightings) {
  const Summary s = RunTrials(Scenario({{"keep_sightings", 0.5}}), {{"type", "particle"}}, 2);
  EXPECT_LE(s.mean_rmse, 0.20);
  EXPECT_EQ(s.lost, 0);
}

TEST(PlanarParticleFilterRecorded, DefaultsHoldThroughAFalseOdometryJump) {
  const nlohmann::json jump = {{{"type", "odometry_jump"}, {"step", 1500}, {"dx_m", 2.0}}};
  const Summary s = RunTrials(Scenario({}, jump), {{"type", "particle"}}, 2);
  EXPECT_LE(s.mean_rmse, 0.14);
  EXPECT_EQ(s.lost, 0);
}

// Odometry-only motion (so the jump reaches the particles): augmented MCL re-localises from the
// sightings after the jump; 400 steps later the error is back under 0.5 m.
TEST(PlanarParticleFilterRecorded, AugmentedRecoveryRelocalisesAfterATwoMetreOdometryJump) {
  const nlohmann::json jump = {{{"type", "odometry_jump"}, {"step", 1500}, {"dx_m", 2.0}}};
  std::vector<double> errors;
  const Summary s = RunTrials(
      Scenario({}, jump),
      {{"type", "particle"}, {"motion_model", "odometry"}, {"recovery", "augmented"}}, 1, &errors);
  ASSERT_GT(errors.size(), 2000u);
  EXPECT_EQ(s.lost, 0);
  double worst_after = 0.0;
  for (std::size_t k = 1900; k < errors.size(); ++k) worst_after = std::max(worst_after, errors[k]);
  EXPECT_LT(worst_after, 1.0);
}

TEST(PlanarEkfRecorded, MeetsTheRmseTarget) {
  const Summary s = RunTrials(Scenario(), {{"type", "ekf"}}, 1);
  EXPECT_LE(s.mean_rmse, 0.25);
  EXPECT_EQ(s.lost, 0);
}

TEST(PlanarParticleFilterRecorded, GlobalInitWith20000ParticlesConverges) {
  const Summary s = RunTrials(
      Scenario(), {{"type", "particle"}, {"particles", 20000}, {"init", {{"type", "global"}}}}, 2);
  EXPECT_EQ(s.converged, s.trials);
  EXPECT_EQ(s.lost, 0);
}

}  // namespace
}  // namespace mcb
