// BuildRailPoint: spec validation errors name the field; models files round-trip; trials are
// deterministic and the simulated world is shared between filter settings (common random
// numbers).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "mcb/robots/rail/calib/rail_calibration.h"
#include "mcb/robots/rail/rail_models_json.h"
#include "robots/rail/rail_point.h"
#include "runner/point_builder.h"
#include "support/build_context.h"
#include "support/rail_filters.h"

namespace mcb {
namespace {

Expected<TrialRunnerPtr> Build(const nlohmann::json& scenario, const nlohmann::json& filter) {
  return BuildRailPoint(scenario, filter, testing::TestBuildContext());
}

const nlohmann::json kRecorded = {
    {"robot", "rail"}, {"source", {{"type", "recorded"}, {"run", "enmt482/rail/training1.csv"}}}};
const nlohmann::json kSimulated = {
    {"robot", "rail"},
    {"source", {{"type", "simulated"}, {"profile", "enmt482/rail/training1.csv"}}}};
using testing::kRailEkf;

TEST(RailPointSpec, RejectsAnUnknownFilterFieldWithASuggestion) {
  nlohmann::json f = kRailEkf;
  f["fusoin"] = "blue";
  auto p = Build(kRecorded, f);
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().where, "/filter/fusoin");
  EXPECT_NE(p.error().message.find("fusion"), std::string::npos);
}

TEST(RailPointSpec, RejectsAnUnknownSensorAndNamesItsIndex) {
  nlohmann::json f = kRailEkf;
  f["sensors"] = {"sonar1", "ir5"};
  auto p = Build(kRecorded, f);
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().where, "/filter/sensors/1");
  EXPECT_NE(p.error().message.find("unknown sensor \"ir5\""), std::string::npos)
      << p.error().message;
  f["sensors"] = {"sonar1", "sonar1"};
  EXPECT_NE(Build(kRecorded, f).error().message.find("twice"), std::string::npos);
}

TEST(RailPointSpec, RejectsBadEnumValuesRangesAndSources) {
  nlohmann::json f = kRailEkf;
  f["fusion"] = "kalman";
  EXPECT_EQ(Build(kRecorded, f).error().where, "/filter/fusion");
  f = kRailEkf;
  f["gate_probability"] = 1.5;
  EXPECT_EQ(Build(kRecorded, f).error().where, "/filter/gate_probability");
  nlohmann::json s = kRecorded;
  s["source"]["run"] = "enmt482/rail/missing.csv";
  EXPECT_EQ(Build(s, kRailEkf).error().where, "/scenario/source/run");
  s = kRecorded;
  s["source"]["run"] = "../../etc/passwd";
  EXPECT_FALSE(Build(s, kRailEkf).ok());
  s = kRecorded;
  s["source"]["models"] = "nope.json";
  EXPECT_EQ(Build(s, kRailEkf).error().where, "/scenario/source/models");
  s = kRecorded;
  s["robot"] = "planar";
  EXPECT_EQ(Build(s, kRailEkf).error().where, "/scenario/robot");
}

TEST(RailPointSpec, EmptyFilterObjectGetsTheDocumentedDefaults) {
  auto p = Build(kRecorded, {{"type", "ekf"}});
  ASSERT_TRUE(p.ok()) << Describe(p.error());
  EXPECT_TRUE((*p)->has_truth());
}

TEST(RailModelsJson, RoundTripsAndRejectsABrokenFile) {
  auto root = DataRoot::Find("");
  auto c = ReadRailLog(root->dir() / "enmt482/rail/calibration.csv", "calibration.csv");
  auto t = ReadRailLog(root->dir() / "enmt482/rail/training1.csv", "training1.csv");
  auto m = CalibrateRail(*c, *t, {});
  ASSERT_TRUE(m.ok());
  const std::string text = RailModelsToJson(*m);
  auto back = RailModelsFromJson(text, "models.json");
  ASSERT_TRUE(back.ok()) << Describe(back.error());
  EXPECT_EQ(RailModelsToJson(*back), text);
  auto j = nlohmann::json::parse(text);
  j["sensors"]["ir3"]["params"] = {1, 2};
  auto bad = RailModelsFromJson(j.dump(), "models.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().where.find("/sensors/ir3/params"), std::string::npos);
  EXPECT_FALSE(RailModelsFromJson("{", "models.json").ok());
}

struct TruthRecorder : StepSink {
  std::vector<double> truth, estimate;
  void OnStep(const StepRecord& r) override {
    truth.push_back(r.truth[0]);
    estimate.push_back(r.estimate[0]);
  }
};

TEST(RailSimulation, SameTrialIsDeterministicAndSharesItsWorldAcrossFilters) {
  auto a = Build(kSimulated, kRailEkf);
  nlohmann::json other = kRailEkf;
  other["sensors"] = {"sonar1", "sonar2"};
  other["fusion"] = "blue";
  auto b = Build(kSimulated, other);
  ASSERT_TRUE(a.ok() && b.ok());
  TruthRecorder a1, a2, b1, a_other_trial;
  (*a)->Run({5, 3}, &a1);
  (*a)->Run({5, 3}, &a2);
  (*b)->Run({5, 3}, &b1);
  (*a)->Run({5, 4}, &a_other_trial);
  EXPECT_EQ(a1.estimate, a2.estimate);
  EXPECT_EQ(a1.truth, b1.truth);           // common random numbers across filter settings
  EXPECT_NE(a1.truth, a_other_trial.truth);  // another trial, another world
}

}  // namespace
}  // namespace mcb
