// Plugins as a user runs them: the two examples (examples/, built with the SDK's
// mcbench_add_estimator_plugin) and deliberately bad test plugins (tests/plugins/) through the
// real `mcbench` binary with --plugin-dir and MCBENCH_PLUGIN_PATH.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_fixture.h"

namespace {
namespace fs = std::filesystem;
using mcb::testing::CliResult;
using mcb::testing::Slurp;
using nlohmann::json;

const std::string kExamples = MCB_EXAMPLE_PLUGIN_DIR;
const std::string kTestPlugins = MCB_TEST_PLUGIN_DIR;

using mcb::testing::WithoutTiming;

class PluginCli : public mcb::testing::CliTest {
 protected:
  // Runs `spec` with the example plugins; returns the result document.
  json RunExample(const std::string& spec_text, const std::string& extra = "") {
    const auto spec = Write("spec.json", spec_text);
    const auto out = dir_ / "r.json";
    const CliResult r =
        Run("run " + spec.string() + " --plugin-dir " + kExamples + " -o " + out.string() + " " + extra);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? json::parse(Slurp(out)) : json();
  }
};

const char* kUkfSpec = R"({"version": 1, "name": "ukf", "scenario": "lab-sim",
  "filter": {"type": "planar-ukf"}, "trials": 4, "seed": 3})";
const char* kAlphaBetaSpec = R"({"version": 1, "name": "ab", "scenario": "rail-sim",
  "filter": {"type": "rail-alpha-beta"}, "trials": 6, "seed": 3})";

TEST_F(PluginCli, FiltersListsTheBuiltInsAndBothExamplesWithTheirLibraries) {
  const CliResult r = Run("filters --json --plugin-dir " + kExamples);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  std::map<std::string, json> by_type;
  for (const auto& f : j["filters"]) by_type[f["robot"].get<std::string>() + "/" + f["type"].get<std::string>()] = f;
  ASSERT_TRUE(by_type.count("planar/planar-ukf")) << r.out;
  ASSERT_TRUE(by_type.count("rail/rail-alpha-beta")) << r.out;
  EXPECT_EQ(by_type["planar/particle"]["origin"], "built-in");
  EXPECT_EQ(fs::path(by_type["planar/planar-ukf"]["origin"].get<std::string>()).filename(),
            "planar_ukf.so");
  bool has_alpha = false;
  for (const auto& p : by_type["rail/rail-alpha-beta"]["parameters"])
    has_alpha = has_alpha || (p["name"] == "alpha" && p["type"] == "number");
  EXPECT_TRUE(has_alpha) << by_type["rail/rail-alpha-beta"].dump();
}

TEST_F(PluginCli, UkfRunsBesideTheEkfAndTheParticleFilterInOneListSweepWithPairedIntervals) {
  const json doc = RunExample(R"({"version": 1, "scenario": "lab-sim", "trials": 4, "seed": 5,
    "filter": {"type": "particle", "particles": 300},
    "sweep": {"method": "list", "points": [{"filter": {"type": "ekf"}},
                                           {"filter": {"type": "particle", "particles": 300}},
                                           {"filter": {"type": "planar-ukf"}},
                                           {"filter": {"type": "ekf", "range_sigma_m": 0.07,
                                            "range_sigma_per_m": 0.0, "bearing_sigma_rad": 0.05,
                                            "bearing_sigma_per_m": 0.0, "orientation_sigma_rad": 0.3,
                                            "orientation_sigma_per_m": 0.0,
                                            "sigma_grows_with_range": true,
                                            "bearing_grows_with_range": true, "alpha1": 0.0005,
                                            "alpha2": 0.0005, "alpha3": 0.0005, "alpha4": 0.0001,
                                            "rot_floor_rad": 0.002, "trans_floor_m": 0.002,
                                            "odometry_translation_bias": 0.0,
                                            "odometry_rotation_bias": 0.0}}]}})");
  ASSERT_EQ(doc["points"].size(), 4U) << doc.dump();
  for (const auto& p : doc["points"]) {
    EXPECT_EQ(p["failures"]["errors"], 0) << p.dump();
    EXPECT_LT(p["metrics"]["position_rmse"]["mean"].get<double>(), 0.5) << p["params"].dump();
  }
  const json& ukf = doc["points"][2];
  EXPECT_EQ(ukf["params"]["filter"]["type"], "planar-ukf");
  // With the same motion and sensor models as the EKF (the UKF's defaults are the course's
  // hand-set noise, the EKF's named variant lab-ekf-course-noise: point 3) a UKF should be about
  // as accurate (within its 4-trial noise; examples/planar_ukf/README.md has the figures).
  EXPECT_LT(ukf["metrics"]["position_rmse"]["mean"].get<double>(),
            1.5 * doc["points"][3]["metrics"]["position_rmse"]["mean"].get<double>());
  ASSERT_TRUE(ukf.contains("paired")) << ukf.dump();
  EXPECT_TRUE(ukf["paired"].contains("position_rmse")) << ukf["paired"].dump();
}

TEST_F(PluginCli, ExamplesGiveIdenticalResultsOnOneAndTwoThreadsAndWhenShardedAndMerged) {
  for (const char* spec_text : {kUkfSpec, kAlphaBetaSpec}) {
    const json one = RunExample(spec_text, "--threads 1");
    const json two = RunExample(spec_text, "--threads 2");
    ASSERT_FALSE(one.is_null());
    EXPECT_EQ(WithoutTiming(one), WithoutTiming(two)) << spec_text;
    const auto spec = Write("spec.json", spec_text);
    for (int k = 0; k < 2; ++k) {
      const CliResult r = Run("run " + spec.string() + " --plugin-dir " + kExamples + " --shard " +
                              std::to_string(k) + "/2 -o " + (dir_ / ("s" + std::to_string(k) + ".json")).string());
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    const CliResult m = Run("merge " + (dir_ / "s0.json").string() + " " + (dir_ / "s1.json").string() +
                            " -o " + (dir_ / "m.json").string());
    ASSERT_EQ(m.exit_code, 0) << m.err;
    EXPECT_EQ(WithoutTiming(json::parse(Slurp(dir_ / "m.json"))), WithoutTiming(one)) << spec_text;
  }
}

TEST_F(PluginCli, AlphaBetaTracksTheSimulatedRailAndItsCovarianceIsPlausible) {
  const json doc = RunExample(kAlphaBetaSpec);
  const json& m = doc["points"][0]["metrics"];
  EXPECT_LT(m["position_rmse"]["mean"].get<double>(), 0.05) << m.dump();
  // A consistent 1-dof filter has ANEES 1; an order of magnitude either way is a broken one.
  EXPECT_GT(m["nees_mean"]["mean"].get<double>(), 0.1) << m.dump();
  EXPECT_LT(m["nees_mean"]["mean"].get<double>(), 10.0) << m.dump();
}

TEST_F(PluginCli, APluginResultGoesThroughTheGateLikeAnyFilter) {
  const json base = RunExample(kUkfSpec);
  std::ofstream(dir_ / "base.json") << base.dump();
  std::string slower = kUkfSpec;
  slower.replace(slower.find("\"planar-ukf\"}"), 13, R"("planar-ukf", "range_sigma_m": 2.0})");
  const json cur = RunExample(slower);
  std::ofstream(dir_ / "cur.json") << cur.dump();
  const CliResult same = Run("gate --baseline " + (dir_ / "base.json").string() + " --current " +
                             (dir_ / "base.json").string());
  EXPECT_EQ(same.exit_code, 0) << same.out << same.err;
  EXPECT_NE(same.out.find("position_rmse"), std::string::npos) << same.out;
  const CliResult worse = Run("gate --baseline " + (dir_ / "base.json").string() + " --current " +
                              (dir_ / "cur.json").string() + " --json " + (dir_ / "v.json").string());
  EXPECT_NE(worse.out.find("position_rmse"), std::string::npos) << worse.out;
  EXPECT_TRUE(fs::exists(dir_ / "v.json"));
}

TEST_F(PluginCli, PluginParametersAreValidatedByNameLikeBuiltInOnes) {
  std::string bad = kUkfSpec;
  bad.replace(bad.find("\"planar-ukf\"}"), 13, R"("planar-ukf", "ukf_alpha": 5})");
  auto spec = Write("bad.json", bad);
  CliResult r = Run("run " + spec.string() + " --plugin-dir " + kExamples);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/filter/ukf_alpha"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("out of range"), std::string::npos) << r.err;

  std::string typo = kUkfSpec;
  typo.replace(typo.find("\"planar-ukf\"}"), 13, R"("planar-ukf", "nis_gat": 5})");
  spec = Write("typo.json", typo);
  r = Run("run " + spec.string() + " --plugin-dir " + kExamples);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("did you mean \"nis_gate\""), std::string::npos) << r.err;

  const std::string swept = R"({"version": 1, "scenario": "lab-sim", "trials": 2, "seed": 1,
    "filter": {"type": "planar-ukf"},
    "sweep": {"method": "grid", "parameters": {"filter.range_sigma_m": {"values": [0.05, 0.2]}}}})";
  const json doc = RunExample(swept);
  ASSERT_EQ(doc["points"].size(), 2U);
  EXPECT_EQ(doc["points"][1]["params"]["filter.range_sigma_m"], 0.2);
}

TEST_F(PluginCli, AnUnknownTypeSaysHowToListFiltersAndAPluginPathInTheEnvironmentLoads) {
  const auto spec = Write("spec.json", kUkfSpec);
  CliResult r = Run("run " + spec.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown filter type \"planar-ukf\""), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("mcbench filters"), std::string::npos) << r.err;
  r = Run("run " + spec.string() + " --plugin-dir " + kExamples + " --plugin-dir " + kExamples);
  EXPECT_EQ(r.exit_code, 2) << "the same type twice is a conflict";
  EXPECT_NE(r.err.find("already taken"), std::string::npos) << r.err;
  const std::string with_env = "MCBENCH_PLUGIN_PATH=/nonexistent-ignored-not:" + kExamples + " ";
  const int status = std::system((with_env + std::string(MCB_BINARY_DIR) + "/mcbench filters >" +
                                  (dir_ / "f.txt").string() + " 2>&1").c_str());
  EXPECT_NE(WEXITSTATUS(status), 0) << "a missing directory in MCBENCH_PLUGIN_PATH is an error";
  EXPECT_NE(Slurp(dir_ / "f.txt").find("/nonexistent-ignored-not"), std::string::npos);
  const int ok = std::system(("MCBENCH_PLUGIN_PATH=" + kExamples + " " + MCB_BINARY_DIR +
                              "/mcbench filters >" + (dir_ / "g.txt").string() + " 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(ok), 0) << Slurp(dir_ / "g.txt");
  EXPECT_NE(Slurp(dir_ / "g.txt").find("planar-ukf"), std::string::npos);
}

TEST_F(PluginCli, ABrokenPluginLibraryIsAClearErrorNamingTheLibrary) {
  const CliResult r = Run("filters --plugin-dir " + kTestPlugins + "/abi_mismatch");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("abi_mismatch.so"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ABI"), std::string::npos) << r.err;
  const CliResult missing = Run("filters --plugin-dir " + (dir_ / "nope").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nope"), std::string::npos) << missing.err;
}

TEST_F(PluginCli, NanCovarianceAndThrownExceptionsFailTheTrialsNotTheJob) {
  for (const std::string name : {"nan_cov", "throws"}) {
    const std::string type = name == "nan_cov" ? "nan-cov" : "throws";
    const auto spec = Write("spec.json", R"({"version": 1, "scenario": "lab-sim", "trials": 3,
      "seed": 1, "filter": {"type": ")" + type + R"("}})");
    const auto out = dir_ / "r.json";
    const CliResult r = Run("run " + spec.string() + " --plugin-dir " + kTestPlugins + "/" + name +
                            " -o " + out.string());
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    const json doc = json::parse(Slurp(out));
    EXPECT_EQ(doc["points"][0]["failures"]["errors"], 3) << name << ": " << doc["points"][0].dump();
    const std::string message = doc["points"][0]["errors"][0]["message"].dump();
    EXPECT_NE(message.find(name == "nan_cov" ? "non-finite" : "exception"), std::string::npos)
        << name << ": " << message;
  }
}

}  // namespace
