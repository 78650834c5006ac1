// The gate on real results: small rail-sim EKF jobs run through PlanJob/RunJob and read back from
// their JSON (gate_results.h). Seeds are fixed, so every verdict here is deterministic.
#include "mcb/gate/gate.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "engine/gate/gate_results.h"

namespace mcb::gate {
namespace {

using testing::RailSpec;
using testing::RunResult;

const GateRow* Row(const GateReport& r, const std::string& metric, const std::string& point = "-") {
  for (const auto& row : r.rows)
    if (row.metric == metric && row.point == point) return &row;
  return nullptr;
}

GateReport MustCompare(const JobResult& b, const JobResult& c, CompareOptions o = {}) {
  auto r = Compare(b, c, o);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : Describe(r.error()));
  return r.ok() ? *r : GateReport{};
}

TEST(Gate, IdenticalResultsPassExactly) {
  const JobResult r = RunResult(RailSpec(7));
  const GateReport report = MustCompare(r, r, CompareOptions{DefaultGateOptions(), /*strict=*/true});
  EXPECT_FALSE(report.failed);
  EXPECT_EQ(report.ExitCode(), 0);
  EXPECT_TRUE(report.paired);
  int accuracy_rows = 0;
  for (const auto& row : report.rows) {
    if (row.timing) continue;
    ++accuracy_rows;
    EXPECT_EQ(row.method, Method::kIdentical) << row.metric;
    EXPECT_EQ(row.change, 0.0) << row.metric;
    EXPECT_TRUE(row.verdict == Verdict::kPass || row.verdict == Verdict::kInfo) << row.metric;
  }
  EXPECT_GE(accuracy_rows, 5);
  ASSERT_NE(Row(report, "position_rmse"), nullptr);
}

TEST(Gate, WorseSensorNoiseScaleIsARegressionByThePairedRule) {
  const JobResult base = RunResult(RailSpec(7));
  // Every sensor's sigma ten times too large (a mis-scaled noise model), same seed and trials:
  // the same simulated worlds, every trial worse (per-trial RMSE 12-32 mm against 3-8 mm). Not
  // sonar2 alone: its error is heavy-tailed (about a fifth of its worlds lost for a while, see
  // below), so whether 20 trials make its paired interval clear of 0 depends on the stream.
  const JobResult worse = RunResult(RailSpec(7, R"(, "sigma_scale": 10)"));
  const GateReport report = MustCompare(base, worse);
  EXPECT_TRUE(report.paired);
  const GateRow* rmse = Row(report, "position_rmse");
  ASSERT_NE(rmse, nullptr);
  EXPECT_EQ(rmse->method, Method::kPaired);
  EXPECT_EQ(rmse->verdict, Verdict::kRegressed) << rmse->baseline << " -> " << rmse->current;
  EXPECT_GT(rmse->ci95_lo, rmse->tolerance_abs);
  EXPECT_TRUE(report.failed);
  EXPECT_EQ(report.ExitCode(), 1);
  // The other way round the same change is an improvement and passes.
  const GateReport back = MustCompare(worse, base);
  EXPECT_EQ(Row(back, "position_rmse")->verdict, Verdict::kImproved);
}

TEST(Gate, NoiseWithinTolerancePasses) {
  const JobResult base = RunResult(RailSpec(7));
  JobResult noisy = base;
  // +-1% per-trial jitter on every position metric: the paired CI stays inside 5%.
  for (auto& p : noisy.points)
    for (std::size_t k = 0; k < p.outcomes.size(); ++k)
      for (Metric m : {Metric::kPositionRmse, Metric::kPositionMae, Metric::kPositionP95, Metric::kPositionMax})
        p.outcomes[k].metrics[static_cast<int>(m)] *= k % 2 == 0 ? 1.01 : 0.99;
  const GateReport report = MustCompare(base, noisy, CompareOptions{DefaultGateOptions(), true});
  EXPECT_FALSE(report.failed);
  EXPECT_EQ(Row(report, "position_rmse")->method, Method::kPaired);
  EXPECT_EQ(Row(report, "position_rmse")->verdict, Verdict::kPass);
  // A consistent +1% shift passes at 5% but is a regression at a 0.1% tolerance.
  JobResult shifted = base;
  for (auto& p : shifted.points)
    for (auto& o : p.outcomes) o.metrics[static_cast<int>(Metric::kPositionMax)] *= 1.01;
  EXPECT_EQ(Row(MustCompare(base, shifted), "position_max")->verdict, Verdict::kPass);
  CompareOptions tight;
  ASSERT_FALSE(ApplyToleranceOption("position_max=0.1%", &tight.gate).has_value());
  EXPECT_EQ(Row(MustCompare(base, shifted, tight), "position_max")->verdict, Verdict::kRegressed);
}

TEST(Gate, DifferentSeedsUseTheUnpairedWelchTest) {
  const JobResult a = RunResult(RailSpec(7));
  const JobResult b = RunResult(RailSpec(8));
  const GateReport report = MustCompare(a, b);
  EXPECT_FALSE(report.paired);
  const GateRow* rmse = Row(report, "position_rmse");
  ASSERT_NE(rmse, nullptr);
  EXPECT_EQ(rmse->method, Method::kWelch);
  EXPECT_TRUE(std::isfinite(rmse->mann_whitney_p));
  EXPECT_LT(rmse->ci95_lo, rmse->change);
  EXPECT_FALSE(report.failed);  // the same filter on other worlds: no regression at 5%
  bool warned = false;
  for (const auto& w : report.warnings) warned = warned || w.find("Welch") != std::string::npos;
  EXPECT_TRUE(warned);
  // A clearly worse filter is still caught without pairing. Its error is heavy-tailed (sonar2
  // alone loses a few of its worlds for a while: per-trial RMSE 5 mm to 0.33 m), so 40 trials
  // of it: with 20 the Welch interval reached just below 0 on seed 8 (+0.037 [-0.0001, +0.074]).
  const GateReport worse =
      MustCompare(a, RunResult(RailSpec(8, R"(, "sensors": ["sonar2"])", "", 40)));
  EXPECT_EQ(Row(worse, "position_rmse")->verdict, Verdict::kRegressed);
}

TEST(Gate, HigherIsBetterMetricsRegressWhenTheyDrop) {
  const JobResult base = RunResult(RailSpec(7));
  JobResult lower = base, higher = base;
  for (auto& p : lower.points)
    for (auto& o : p.outcomes) o.metrics[static_cast<int>(Metric::kNeesIn95)] -= 0.1;
  for (auto& p : higher.points)
    for (auto& o : p.outcomes) o.metrics[static_cast<int>(Metric::kNeesIn95)] += 0.1;
  EXPECT_EQ(Row(MustCompare(base, lower), "nees_in95")->verdict, Verdict::kRegressed);
  EXPECT_EQ(Row(MustCompare(base, higher), "nees_in95")->verdict, Verdict::kImproved);
}

TEST(Gate, NeesMeanIsJudgedByItsDistanceFromOne) {
  const JobResult base = RunResult(RailSpec(7));
  JobResult farther = base;
  for (auto& p : farther.points)
    for (auto& o : p.outcomes) {
      double& v = o.metrics[static_cast<int>(Metric::kNeesMean)];
      v = v >= 1.0 ? v + 0.5 : v - 0.5;
    }
  const GateReport report = MustCompare(base, farther);  // Row points into it
  const GateRow* row = Row(report, "nees_mean");
  ASSERT_NE(row, nullptr);
  EXPECT_EQ(row->verdict, Verdict::kRegressed);
}

TEST(Gate, TimingRegressionsWarnUnlessFailOnTiming) {
  const JobResult base = RunResult(RailSpec(7));
  JobResult slow = base;
  for (auto& p : slow.points) p.timing.trials_per_s = base.points[0].timing.trials_per_s * 0.5;
  slow.engine.cpu = "another cpu";
  const GateReport warn = MustCompare(base, slow);
  EXPECT_FALSE(warn.failed);
  EXPECT_EQ(warn.timing_regressions, 1);
  EXPECT_FALSE(warn.timings_comparable);
  bool not_comparable = false;
  for (const auto& w : warn.warnings)
    not_comparable = not_comparable || w.find("timings from different machines or builds are not comparable") != std::string::npos;
  EXPECT_TRUE(not_comparable);
  EXPECT_NEAR(Row(warn, "trials_per_s")->change, 0.5, 1e-12);
  CompareOptions fail;
  fail.gate.fail_on_timing = true;
  EXPECT_TRUE(MustCompare(base, slow, fail).failed);
}

TEST(Gate, MissingPointsFailAndNewPointsAreReported) {
  const std::string sweep = R"(, "sweep": {"method": "grid", "parameters": {"filter.sigma_scale": {"values": [1, 2]}}})";
  const std::string one = R"(, "sweep": {"method": "grid", "parameters": {"filter.sigma_scale": {"values": [1]}}})";
  const JobResult two_points = RunResult(RailSpec(7, "", sweep, 10));
  const JobResult one_point = RunResult(RailSpec(7, "", one, 10));
  const GateReport missing = MustCompare(two_points, one_point);
  const GateRow* gone = Row(missing, "(point)", "filter.sigma_scale=2");
  ASSERT_NE(gone, nullptr);
  EXPECT_EQ(gone->verdict, Verdict::kMissing);
  EXPECT_TRUE(missing.failed);
  EXPECT_EQ(Row(missing, "position_rmse", "filter.sigma_scale=1")->method, Method::kIdentical);
  const GateReport added = MustCompare(one_point, two_points);
  EXPECT_EQ(Row(added, "(point)", "filter.sigma_scale=2")->verdict, Verdict::kNew);
  EXPECT_FALSE(added.failed);
}

// A baseline written before a metric existed (here: the bound's crlb_position_rmse and
// efficiency, taken out of a real result file) gates the new metric as "new": reported, never a
// failure, also with --strict; once both results have it, it is gated like any other.
TEST(Gate, AMetricTheBaselineLacksIsNewAndNeverFails) {
  const std::string text = testing::ResultText(RailSpec(7));
  nlohmann::json old = nlohmann::json::parse(text);
  for (auto& p : old["points"])
    for (const char* m : {"crlb_position_rmse", "efficiency"}) {
      ASSERT_TRUE(p["metrics"].contains(m)) << m;
      p["metrics"].erase(m);
      p["per_trial"].erase(m);
    }
  auto baseline = ResultFromJson(old.dump(), "old.json");
  ASSERT_TRUE(baseline.ok()) << Describe(baseline.error());
  const JobResult current = RunResult(RailSpec(7));
  const GateReport report = MustCompare(*baseline, current, CompareOptions{DefaultGateOptions(), /*strict=*/true});
  EXPECT_FALSE(report.failed);
  ASSERT_NE(Row(report, "efficiency"), nullptr);
  EXPECT_EQ(Row(report, "efficiency")->verdict, Verdict::kNew);
  EXPECT_EQ(Row(report, "position_rmse")->method, Method::kIdentical);
  const GateReport both = MustCompare(current, current, CompareOptions{DefaultGateOptions(), true});
  EXPECT_EQ(Row(both, "efficiency")->method, Method::kIdentical);
  EXPECT_EQ(Row(both, "efficiency")->verdict, Verdict::kPass);
  EXPECT_EQ(Row(both, "crlb_position_rmse")->verdict, Verdict::kInfo);
}

TEST(Gate, ResultsOfDifferentScenariosAreBadInput) {
  const JobResult sim = RunResult(RailSpec(7));
  const JobResult recorded = RunResult(R"({"version": 1, "scenario": {"robot": "rail", "source":
      {"type": "recorded", "run": "enmt482/rail/training1.csv"}}, "filter": {"type": "ekf"}, "trials": 1, "seed": 7})");
  auto r = Compare(sim, recorded, CompareOptions{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, "mismatched_specs");
  EXPECT_NE(r.error().message.find("mismatched specs"), std::string::npos);
}

}  // namespace
}  // namespace mcb::gate
