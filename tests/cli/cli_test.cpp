// The `mcbench` binary as a user runs it: exit codes, messages, files written (or not).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/cli_fixture.h"

namespace {
namespace fs = std::filesystem;

using mcb::testing::CliResult;
using mcb::testing::Slurp;
using mcb::testing::WithoutTiming;
using Cli = mcb::testing::CliTest;

const char* kRailSpec = R"({"version": 1, "name": "rail-ekf", "scenario": "rail-training1",
 "filter": {"type": "ekf", "sensors": ["sonar1", "ir3", "ir4"]}, "trials": 1, "seed": 1})";

TEST_F(Cli, RunWritesTheResultTheCsvAndASummaryTable) {
  const auto spec = Write("spec.json", kRailSpec);
  const CliResult r = Run("run " + spec.string() + " -o " + (dir_ / "r.json").string() + " --csv " +
                          (dir_ / "t.csv").string() + " --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("position_rmse"), std::string::npos);
  EXPECT_EQ(r.out.find("map_kappa"), std::string::npos) << "no mapping columns without a map";
  const auto doc = nlohmann::json::parse(Slurp(dir_ / "r.json"));
  EXPECT_EQ(doc["points"][0]["trials"], 1);
  EXPECT_LT(doc["points"][0]["metrics"]["position_rmse"]["mean"].get<double>(), 0.006);
  EXPECT_EQ(doc["engine"]["threads"], 2);
  const std::string csv = Slurp(dir_ / "t.csv");
  EXPECT_EQ(csv.rfind("point,trial,", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2);
  EXPECT_TRUE(r.err.empty()) << "no progress bar when stderr is not a terminal: " << r.err;
}

TEST_F(Cli, BadSpecExitsTwoNamesTheFieldAndWritesNothing) {
  std::string bad = kRailSpec;
  bad.replace(bad.find("\"ir3\""), 5, "\"ir9\"");
  const auto spec = Write("bad.json", bad);
  const CliResult r = Run("run " + spec.string() + " -o " + (dir_ / "r.json").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/filter/sensors/1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ir9"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "r.json"));
}

TEST_F(Cli, MalformedJsonGivesLineAndColumn) {
  const auto spec = Write("broken.json", "{\"version\": 1,\n\"trials\": }");
  const CliResult r = Run("run " + spec.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("line 2, column"), std::string::npos) << r.err;
}

TEST_F(Cli, BadArgumentsExitTwo) {
  const auto spec = Write("spec.json", kRailSpec);
  EXPECT_EQ(Run("run " + spec.string() + " --threads many").exit_code, 2);
  EXPECT_EQ(Run("run " + spec.string() + " --frobnicate").exit_code, 2);
  EXPECT_EQ(Run("run").exit_code, 2);
  EXPECT_EQ(Run("run " + (dir_ / "missing.json").string()).exit_code, 2);
  EXPECT_EQ(Run("run " + spec.string() + " --shard 3/3").exit_code, 2);
  EXPECT_EQ(Run("nosuchcommand").exit_code, 2);
  const CliResult data = Run("run " + spec.string() + " --data /nonexistent-data-root");
  EXPECT_EQ(data.exit_code, 2);
  EXPECT_NE(data.err.find("/nonexistent-data-root"), std::string::npos);
}

TEST_F(Cli, ScenariosListsTheBundledOnes) {
  const CliResult r = Run("scenarios");
  ASSERT_EQ(r.exit_code, 0);
  for (const char* name : {"rail-training1", "rail-test", "rail-sim", "lab-recorded", "lab-sim",
                           "lab-global", "lab-kidnapped"})
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
}

TEST_F(Cli, RailTestRunsWithoutTruthAndReportsNoAccuracy) {
  const auto spec = Write("t.json", R"({"version": 1, "scenario": "rail-test", "trials": 1,
      "filter": {"type": "ekf", "sensors": ["sonar1", "ir3", "ir4"]}})");
  const CliResult r = Run("run " + spec.string() + " -o " + (dir_ / "r.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(Slurp(dir_ / "r.json"));
  EXPECT_FALSE(doc["points"][0]["metrics"].contains("position_rmse"));
  EXPECT_EQ(doc["points"][0]["failures"]["errors"], 0);
}

TEST_F(Cli, ShardsMergeToTheUnsplitResult) {
  const auto spec = Write("s.json", R"({"version": 1, "scenario": "rail-sim", "trials": 6, "seed": 4,
      "filter": {"type": "ekf", "sensors": ["sonar1", "ir4"]}})");
  ASSERT_EQ(Run("run " + spec.string() + " -o " + (dir_ / "full.json").string()).exit_code, 0);
  std::string parts;
  for (int k = 0; k < 2; ++k) {
    const auto part = dir_ / ("part-" + std::to_string(k) + ".json");
    ASSERT_EQ(Run("run " + spec.string() + " --shard " + std::to_string(k) + "/2 -o " + part.string()).exit_code, 0);
    parts += " " + part.string();
  }
  const CliResult m = Run("merge" + parts + " -o " + (dir_ / "merged.json").string());
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_TRUE(WithoutTiming(nlohmann::json::parse(Slurp(dir_ / "merged.json"))) ==
              WithoutTiming(nlohmann::json::parse(Slurp(dir_ / "full.json"))));
  EXPECT_EQ(Run("merge " + (dir_ / "part-0.json").string() + " -o " + (dir_ / "m2.json").string()).exit_code, 2);
}

// The particle filter's kernels have baseline (SSE2), AVX2 and AVX-512 variants that must give
// the same bits (engine/src/core/simd_dispatch.h); MCBENCH_SIMD=baseline or avx2 caps the
// variant. On a CPU without the wider ones the capped runs take what it has and the comparison
// of those holds trivially (the development machine has all three).
TEST_F(Cli, ParticleFilterResultsAreIdenticalOnEveryKernelVariant) {
  const auto spec = Write("pf.json", R"({"version": 1, "scenario": "lab-recorded", "trials": 2,
      "seed": 3, "threads": 1, "filter": {"type": "particle", "particles": 300}})");
  ASSERT_EQ(Run("run " + spec.string() + " -o " + (dir_ / "native.json").string()).exit_code, 0);
  const auto native = nlohmann::json::parse(Slurp(dir_ / "native.json"));
  const std::string simd = native["engine"]["simd"];
  // The variant is recorded: the widest the CPU has.
  EXPECT_TRUE(simd == "avx512" || simd == "avx2" || simd == "baseline") << simd;
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw")) {
    EXPECT_EQ(simd, "avx512");
  }
  for (const std::string cap : {"baseline", "avx2"}) {
    SCOPED_TRACE(cap);
    ::setenv("MCBENCH_SIMD", cap.c_str(), 1);
    const auto out = dir_ / (cap + ".json");
    const CliResult b = Run("run " + spec.string() + " -o " + out.string());
    ::unsetenv("MCBENCH_SIMD");
    ASSERT_EQ(b.exit_code, 0) << b.err;
    const auto capped = nlohmann::json::parse(Slurp(out));
    if (cap == "baseline" || __builtin_cpu_supports("avx2")) {
      EXPECT_EQ(capped["engine"]["simd"], cap);
    }
    EXPECT_EQ(WithoutTiming(capped), WithoutTiming(native));
  }
}

// The rail EKF's default path (one or two sensor error states) and the correlated world's bound
// have baseline and AVX2 variants too (robots/rail/rail_error_states_n.h): the same bits, for the
// default sensors (two error states), for one error state, and for the filter without them.
TEST_F(Cli, RailResultsAreIdenticalOnEveryVariant) {
  for (const char* filter : {R"({"type": "ekf"})", R"({"type": "ekf", "sensors": ["sonar1", "ir4"]})",
                             R"({"type": "ekf", "sensor_error_state": false})"}) {
    SCOPED_TRACE(filter);
    const auto spec = Write("rail.json", std::string(R"({"version": 1, "scenario": "rail-sim", "trials": 3,
        "seed": 5, "threads": 1, "filter": )") + filter + "}");
    ASSERT_EQ(Run("run " + spec.string() + " -o " + (dir_ / "native.json").string()).exit_code, 0);
    const auto native = nlohmann::json::parse(Slurp(dir_ / "native.json"));
    // The bound is in the result (its efficiency), so its bits are compared too.
    ASSERT_TRUE(native.dump().find("efficiency") != std::string::npos);
    for (const std::string cap : {"baseline", "avx2"}) {
      SCOPED_TRACE(cap);
      ::setenv("MCBENCH_SIMD", cap.c_str(), 1);
      const auto out = dir_ / (cap + ".json");
      const CliResult b = Run("run " + spec.string() + " -o " + out.string());
      ::unsetenv("MCBENCH_SIMD");
      ASSERT_EQ(b.exit_code, 0) << b.err;
      EXPECT_EQ(WithoutTiming(nlohmann::json::parse(Slurp(out))), WithoutTiming(native));
    }
  }
}

TEST_F(Cli, TraceWritesOneRowPerStep) {
  const auto spec = Write("spec.json", kRailSpec);
  const CliResult r = Run("trace " + spec.string() + " --trial 0 -o " + (dir_ / "trace.csv").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = Slurp(dir_ / "trace.csv");
  EXPECT_EQ(csv.rfind("step,time_s,has_truth,truth_x_m,truth_v_mps,est_x_m", 0), 0u);
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 1000);
  EXPECT_EQ(Run("trace " + spec.string() + " --trial 1 -o " + (dir_ / "t2.csv").string()).exit_code, 2);
}

TEST_F(Cli, RailCalibrationReportsDelaysAndLagAndWritesTheModelsFile) {
  const fs::path models = dir_ / "models.json";
  const CliResult r = Run("calibrate -o " + models.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Motion model (fitted, from training1.csv)"), std::string::npos) << r.out;
  // sonar2's least-misfit delay (0.43 s) and the smaller one kept are both reported.
  EXPECT_NE(r.out.find("sonar2: least misfit at delay"), std::string::npos) << r.out;
  // sonar1's error correlation over position (c, L), fitted on calibration.csv.
  EXPECT_NE(r.out.find("sonar1: error correlation 0.129 exp(-|dx| / 0.155 m)"), std::string::npos)
      << r.out;
  const auto m = nlohmann::json::parse(Slurp(models));
  EXPECT_GT(m["sensors"]["sonar2"]["delay_s"].get<double>(), 0.3);
  EXPECT_GT(m["motion"]["lag_s"].get<double>(), 0.0);
  const auto spec = Write("m.json", R"({"version": 1, "trials": 1, "seed": 1,
      "scenario": {"robot": "rail", "source": {"type": "recorded",
                   "run": "enmt482/rail/training1.csv", "models": ")" + models.string() + R"("}},
      "filter": {"type": "ekf"}})");
  const CliResult run = Run("run " + spec.string() + " -o " + (dir_ / "r.json").string());
  // A models file is a data path: one outside the data root is refused by name.
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("models"), std::string::npos) << run.err;
  EXPECT_EQ(Run("calibrate --calibration ../outside.csv").exit_code, 2);
  // The file records the drift model it was fitted with (the default per_metre, or the one asked).
  EXPECT_EQ(m["motion"]["drift"], "per_metre");
  EXPECT_NE(r.out.find("drift (filter state and simulation) per_metre"), std::string::npos) << r.out;
  ASSERT_EQ(Run("calibrate --drift-model absolute -o " + models.string()).exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(Slurp(models))["motion"]["drift"], "absolute");
  const CliResult bad = Run("calibrate --drift-model sideways");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--drift-model"), std::string::npos) << bad.err;
}

TEST_F(Cli, PlanarCalibrationReportsCleaningCameraOffsetAndNoise) {
  const CliResult r = Run("calibrate --robot planar");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("steps excluded by the 2 m jump rule"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Camera in base frame"), std::string::npos);
  EXPECT_NE(r.out.find("detection rate by range"), std::string::npos);
  EXPECT_EQ(Run("calibrate --robot boat").exit_code, 2);
  EXPECT_EQ(Run("calibrate --robot planar --run ../outside.csv").exit_code, 2);
}

TEST_F(Cli, MrclamCalibrationPrintsTheHeldOutFitAndTheRobotsOwn) {
  const CliResult r = Run("calibrate --robot planar --dataset utias-mrclam/dataset6 --subject 4");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("MRCLAM utias-mrclam/dataset6, robot 4:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fit_subjects 1,2,3,5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fitted on robot(s) 1,2,3,5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Robot 4's own fit"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("latency: odometry leads the Vicon by 0."), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("m per rad turned"), std::string::npos) << r.out;
  const CliResult two =
      Run("calibrate --robot planar --dataset utias-mrclam/dataset6 --subject 4 --fit-subjects 1,2");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_NE(two.out.find("fitted on robot(s) 1,2:"), std::string::npos) << two.out;
  EXPECT_EQ(two.out.find("first-order lag"), std::string::npos) << two.out;  // the delay alone
  const CliResult lag = Run("calibrate --robot planar --dataset utias-mrclam/dataset6 --subject 4 "
                            "--fit-subjects 1,2 --odometry-response first_order");
  ASSERT_EQ(lag.exit_code, 0) << lag.err;
  EXPECT_NE(lag.out.find("(then a first-order lag of 0.1"), std::string::npos) << lag.out;
  const CliResult bad_lag = Run("calibrate --robot planar --dataset utias-mrclam/dataset6 "
                                "--subject 4 --odometry-response second_order");
  EXPECT_EQ(bad_lag.exit_code, 2);
  EXPECT_NE(bad_lag.err.find("--odometry-response"), std::string::npos) << bad_lag.err;
  const CliResult bad = Run("calibrate --robot planar --dataset utias-mrclam/dataset6 --subject 9");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--subject"), std::string::npos) << bad.err;
  const CliResult none = Run("calibrate --robot planar --dataset utias-mrclam/nothing --subject 1");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("--dataset"), std::string::npos) << none.err;
  EXPECT_EQ(Run("calibrate --robot planar --dataset utias-mrclam/dataset6").exit_code, 2);
  EXPECT_EQ(Run("calibrate --dataset utias-mrclam/dataset6 --subject 1").exit_code, 2);
}

}  // namespace
