// The issue-3 accuracy targets on the recorded lab run (ENMT482 planar data.csv), through the
// sweep-point builder exactly as a job spec reaches it. Monte Carlo: fixed seeds; the bounds are
// the targets themselves (mean position RMSE over the trials vs the cleaned SLAM reference).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "mcb/core/data_cache.h"
#include "mcb/core/data_root.h"
#include "mcb/runner/trial.h"
#include "mcb/stats/consistency.h"
#include "mcb/stats/trial_metrics.h"
#include "robots/planar/planar_point.h"
#include "runner/point_builder.h"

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

// Odometry-only motion (so the jump reaches the particles): within 100 steps of a 2 m false jump
// augmented MCL has re-localised from the sightings (mean error < 0.3 m from step 1600 on),
// while the filter without recovery is still far off over steps 1600-1700 (> 0.5 m; seed fixed,
// both deterministic). Regularisation is off in both: its jitter alone brings the filter without
// recovery back to about 0.33 m. What the filter without recovery does later is chance, not
// recovery: on this trial it wandered off again to 3 m with the previous default noise and came
// back by step 1700 with the refitted one (traces of 12 other trials, both noises: back by step
// 1800-1900 in most, lost in a few), so it is not held beyond step 1700.
TEST(PlanarParticleFilterRecorded, AugmentedRecoveryRelocalisesAfterATwoMetreOdometryJump) {
  const nlohmann::json jump = {{{"type", "odometry_jump"}, {"step", 1500}, {"dx_m", 2.0}}};
  auto mean_error = [&](const char* recovery, std::size_t from, std::size_t to, Summary* s) {
    std::vector<double> errors;
    *s = RunTrials(Scenario({}, jump),
                   {{"type", "particle"}, {"motion_model", "odometry"}, {"recovery", recovery},
                    {"regularization", 0.0}},
                   1,
                   &errors);
    EXPECT_GT(errors.size(), 1800u);
    double sum = 0.0;
    int n = 0;
    for (std::size_t k = from; k < std::min(to, errors.size()); ++k)
      if (errors[k] >= 0.0) {
        sum += errors[k];
        ++n;
      }
    return n > 0 ? sum / n : std::numeric_limits<double>::infinity();
  };
  Summary augmented, none;
  const double e_augmented = mean_error("augmented", 1600, std::numeric_limits<std::size_t>::max(), &augmented);
  const double e_none = mean_error("none", 1600, 1700, &none);
  std::printf("  mean error: augmented %.3f m from step 1600; none %.3f m over 1600-1700\n",
              e_augmented, e_none);
  EXPECT_LT(e_augmented, 0.3);
  EXPECT_GT(e_none, 0.5);
  EXPECT_EQ(augmented.lost, 0);
}

// KLD-sampling: with a concentrated posterior the particle count falls well below the maximum
// (the bound stays near min_particles while tracking) and accuracy holds.
TEST(PlanarParticleFilterRecorded, KldSamplingAdaptsTheParticleCount) {
  const Summary s = RunTrials(
      Scenario(),
      {{"type", "particle"}, {"particles", 5000}, {"adaptive", true}, {"min_particles", 300}}, 1);
  ASSERT_EQ(s.outcomes.size(), 1u);
  const TrialOutcome& o = s.outcomes[0];
  const double mean_particles =
      static_cast<double>(o.particle_steps) / static_cast<double>(o.steps);
  EXPECT_GE(mean_particles, 300.0);
  EXPECT_LT(mean_particles, 2500.0);
  EXPECT_LE(s.mean_rmse, 0.2);
  EXPECT_EQ(s.lost, 0);
}

// The report's variants (closest-beacon weighting, spread recovery) run and stay localised.
TEST(PlanarParticleFilterRecorded, ReportVariantsStayLocalised) {
  const Summary s = RunTrials(
      Scenario(), {{"type", "particle"}, {"weighting", "closest"}, {"recovery", "spread"}}, 1);
  EXPECT_LE(s.mean_rmse, 0.25);
  EXPECT_EQ(s.lost, 0);
}

TEST(PlanarEkfRecorded, MeetsTheRmseTarget) {
  const Summary s = RunTrials(Scenario(), {{"type", "ekf"}}, 1);
  EXPECT_LE(s.mean_rmse, 0.25);
  EXPECT_EQ(s.lost, 0);
  // The SLAM reference has errors of its own: the NEES against the filter's covariance plus
  // the reference's is reported beside the plain one and is smaller at every step (P + R >= P),
  // so its mean is smaller and its in-band fraction differs.
  ASSERT_EQ(s.outcomes.size(), 1u);
  const TrialOutcome& o = s.outcomes[0];
  const double plain = o.Get(Metric::kNeesMean), with_ref = o.Get(Metric::kNeesRefMean);
  std::printf("  EKF vs SLAM: nees_mean %.3f, nees_ref_mean %.3f; in95 %.3f, %.3f\n", plain, with_ref,
              o.Get(Metric::kNeesIn95), o.Get(Metric::kNeesRefIn95));
  ASSERT_TRUE(std::isfinite(with_ref));
  EXPECT_LT(with_ref, plain);
  EXPECT_GT(with_ref, 0.0);
  EXPECT_TRUE(std::isfinite(o.Get(Metric::kNeesRefIn95)));
  EXPECT_NE(o.Get(Metric::kNeesRefIn95), o.Get(Metric::kNeesIn95));
}

TEST(PlanarParticleFilterRecorded, GlobalInitWith20000ParticlesConverges) {
  const Summary s = RunTrials(
      Scenario(), {{"type", "particle"}, {"particles", 20000}, {"init", {{"type", "global"}}}}, 2);
  EXPECT_EQ(s.converged, s.trials);
  EXPECT_EQ(s.lost, 0);
}

nlohmann::json LoadBundled(const std::string& file, nlohmann::json* recommended) {
  std::ifstream in(std::string(MCB_SOURCE_DIR) + "/scenarios/" + file);
  nlohmann::json j = nlohmann::json::parse(in);
  *recommended = j["recommended_filter"];
  j.erase("name");
  j.erase("description");
  j.erase("recommended_filter");
  return j;
}

TEST(PlanarBundledScenarios, EveryPlanarScenarioBuildsWithItsRecommendedFilter) {
  auto root = DataRoot::Find("");
  ASSERT_TRUE(root.ok());
  DataCache cache;
  for (const char* f : {"lab_recorded.json", "lab_sim.json", "lab_global.json", "lab_kidnapped.json"}) {
    nlohmann::json filter;
    const nlohmann::json scenario = LoadBundled(f, &filter);
    auto runner = BuildPlanarPoint(scenario, filter, BuildContext{*root, cache});
    EXPECT_TRUE(runner.ok()) << f << ": " << (runner.ok() ? "" : Describe(runner.error()));
  }
}

// The simulated lab odometry reports 1.43% more distance than the robot drives (the bias the
// calibration fits); the filters take it out by default. 100 EKF trials (about 2 s): with the
// correction the ANEES test (chi2(300)/300 = [0.85, 1.17]) judges the EKF consistent and each
// trial keeps >= 0.9 of its steps inside the 3-dof band; without it (the previous default) the
// ANEES is larger on the same worlds and the RMSE worse (seed 21: 1.18 vs 1.09, 0.066 vs 0.056 m).
TEST(PlanarBundledScenarios, OdometryBiasCorrectionMakesTheEkfConsistentOnLabSim) {
  nlohmann::json filter;
  const nlohmann::json scenario = LoadBundled("lab_sim.json", &filter);
  auto judge = [](const Summary& s) {
    StepNeesSums sums;
    for (const auto& o : s.outcomes) sums.Add(o);
    return TestPoint(s.outcomes, sums);
  };
  const Summary with = RunTrials(scenario, {{"type", "ekf"}}, 100);
  const Summary without = RunTrials(
      scenario, {{"type", "ekf"}, {"odometry_translation_bias", 0.0}, {"odometry_rotation_bias", 0.0}}, 100);
  const PointConsistency c = judge(with), c0 = judge(without);
  std::printf("  ANEES with the bias correction %.3f (%s), without %.3f (%s)\n", c.nees.mean_per_dof,
              std::string(VerdictName(c.nees.verdict)).c_str(), c0.nees.mean_per_dof,
              std::string(VerdictName(c0.nees.verdict)).c_str());
  EXPECT_EQ(c.nees.verdict, Verdict::kConsistent) << c.nees.mean_per_dof;
  double in95 = 0.0;
  for (const auto& o : with.outcomes) in95 += o.Get(Metric::kNeesIn95) / 100.0;
  EXPECT_GE(in95, 0.90);
  EXPECT_GT(c0.nees.mean_per_dof, c.nees.mean_per_dof + 0.03);
  EXPECT_LT(with.mean_rmse, without.mean_rmse);
}

// Global localisation on a simulated world (exact truth), N = 5000, 2 trials: before convergence
// the NEES is in the thousands (a cloud over the map, its mean between modes); once the filter
// has found the robot its covariance covers the error (seed 21, 4 trials: NEES per dof 1.09
// after step 203 in the slowest, in95 0.96). Bounds: a time average over about 3000 steps of a
// 3-dof NEES, within 0.7-1.5 of 1.
TEST(PlanarBundledScenarios, AfterGlobalInitTheCovarianceCoversTheErrorOnceConverged) {
  nlohmann::json filter;
  const nlohmann::json scenario = LoadBundled("lab_sim.json", &filter);
  const Summary s = RunTrials(scenario, {{"type", "particle"}, {"particles", 5000}, {"init", {{"type", "global"}}}}, 2);
  ASSERT_EQ(s.converged, s.trials);
  for (const auto& o : s.outcomes) {
    const double after = o.Get(Metric::kNeesConvergedMean);
    std::printf("  converged at step %.0f: NEES per dof %.3f over the run, %.3f from there on\n",
                o.Get(Metric::kConvergedStep), o.Get(Metric::kNeesMean), after);
    EXPECT_GT(after, 0.7);
    EXPECT_LT(after, 1.5);
  }
}

// Simulated world: the recommended particle filter tracks; after the kidnap (step 1500, ~17 m)
// it re-localises within 200 steps and stays localised.
TEST(PlanarBundledScenarios, SimulatedAndKidnappedRunsEndLocalised) {
  nlohmann::json filter;
  Summary s = RunTrials(LoadBundled("lab_sim.json", &filter), filter, 1);
  EXPECT_EQ(s.lost, 0);
  EXPECT_LT(s.mean_rmse, 0.2);
  // The simulated truth is exact: no reference-corrected NEES.
  ASSERT_EQ(s.outcomes.size(), 1u);
  EXPECT_TRUE(std::isfinite(s.outcomes[0].Get(Metric::kNeesMean)));
  EXPECT_TRUE(std::isnan(s.outcomes[0].Get(Metric::kNeesRefMean)));
  s = RunTrials(LoadBundled("lab_kidnapped.json", &filter), filter, 1);
  EXPECT_EQ(s.lost, 0);
  ASSERT_EQ(s.outcomes.size(), 1u);
  EXPECT_LT(s.outcomes[0].Get(Metric::kConvergedStep), 1700.0);
}

}  // namespace
}  // namespace mcb
