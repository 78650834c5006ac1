// BuildRailPoint: spec validation errors name the field; models files round-trip; trials are
// deterministic and the simulated world is shared between filter settings (common random
// numbers).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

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


// A models file records the drift model its motion was fitted with (written by calibrate; inferred
// from the fields in files written before). The built-in EKF reuses the file's motion when it asks
// for the same drift model (then the trial equals the one fitted from the runs), and refuses a
// file fitted with another at /filter/drift_model, naming the file and both models.
TEST(RailModelsFile, IsReusedWithItsOwnDriftModelAndRefusedWithAnother) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("mcb_rail_models_" + std::to_string(::getpid()));
  fs::create_directories(dir / "enmt482/rail");
  const fs::path shared = testing::TestDataRoot().dir() / "enmt482/rail";
  for (const char* f : {"training1.csv", "calibration.csv"})
    fs::copy_file(shared / f, dir / "enmt482/rail" / f, fs::copy_options::overwrite_existing);
  auto c = ReadRailLog(shared / "calibration.csv", "calibration.csv");
  auto t = ReadRailLog(shared / "training1.csv", "training1.csv");
  ASSERT_TRUE(c.ok() && t.ok());
  RailCalibrationOptions absolute;
  absolute.motion.drift = RailDrift::kAbsolute;
  auto per_metre_models = CalibrateRail(*c, *t, {});  // the default drift model
  auto absolute_models = CalibrateRail(*c, *t, absolute);
  ASSERT_TRUE(per_metre_models.ok() && absolute_models.ok());
  EXPECT_EQ(per_metre_models->motion.drift, RailDrift::kPerMetre);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name, std::ios::binary) << text;
  };
  write("per_metre.json", RailModelsToJson(*per_metre_models));
  write("absolute.json", RailModelsToJson(*absolute_models));
  auto old = nlohmann::json::parse(RailModelsToJson(*absolute_models));
  old["motion"].erase("drift");  // a file written before the field: absolute by its fields
  write("old.json", old.dump());

  DataRoot root(dir);
  DataCache cache;
  const BuildContext ctx{root, cache};
  auto with = [&](const char* models, nlohmann::json filter) {
    nlohmann::json s = kRecorded;
    s["source"]["models"] = models;
    return BuildRailPoint(s, filter, ctx);
  };
  auto fitted = BuildRailPoint(kRecorded, kRailEkf, ctx);
  auto reused = with("per_metre.json", kRailEkf);
  ASSERT_TRUE(fitted.ok()) << Describe(fitted.error());
  ASSERT_TRUE(reused.ok()) << Describe(reused.error());
  TruthRecorder a, b;
  (*fitted)->Run({1, 0}, &a);
  (*reused)->Run({1, 0}, &b);
  ASSERT_FALSE(a.estimate.empty());
  EXPECT_EQ(a.estimate, b.estimate);

  for (const char* file : {"absolute.json", "old.json"}) {
    auto refused = with(file, kRailEkf);
    ASSERT_FALSE(refused.ok()) << file;
    EXPECT_EQ(refused.error().where, "/filter/drift_model");
    const std::string& msg = refused.error().message;
    EXPECT_NE(msg.find(file), std::string::npos) << msg;
    EXPECT_NE(msg.find("fitted with \"absolute\""), std::string::npos) << msg;
    EXPECT_NE(msg.find("--drift-model per_metre"), std::string::npos) << msg;
    nlohmann::json f = kRailEkf;
    f["drift_model"] = "absolute";
    EXPECT_TRUE(with(file, f).ok()) << file;
  }
  auto wrong_way = nlohmann::json(kRailEkf);
  wrong_way["drift_model"] = "absolute";
  EXPECT_EQ(with("per_metre.json", wrong_way).error().where, "/filter/drift_model");
  fs::remove_all(dir);
}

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

// A standstill (rail_trial.h, hold_at_rest): the simulated robot does not move while the
// modelled speed is 0, its readings repeat the arrival's errors, and the bound takes no
// information from them; the EKF holds its belief there. Treating the repeats as independent
// (hold_at_rest false) makes the filter optimistic at rest: its sigma shrinks under an error
// that stays.
struct RestRecorder : StepSink {
  std::vector<StepRecord> steps;
  void OnStep(const StepRecord& r) override { steps.push_back(r); }
};

TEST(RailSimulation, AtRestTheWorldAndTheEkfHoldStill) {
  nlohmann::json off = kRailEkf;
  off["hold_at_rest"] = false;
  auto held = Build(kSimulated, kRailEkf), independent = Build(kSimulated, off);
  ASSERT_TRUE(held.ok() && independent.ok());
  constexpr int kTrials = 20;
  std::size_t rest = 0, inside_held = 0, inside_independent = 0;
  double nees_held = 0.0, nees_independent = 0.0;
  for (int t = 0; t < kTrials; ++t) {
    RestRecorder h, i;
    (*held)->Run({7, static_cast<std::uint64_t>(t)}, &h);
    (*independent)->Run({7, static_cast<std::uint64_t>(t)}, &i);
    ASSERT_EQ(h.steps.size(), i.steps.size());
    for (std::size_t k = 1; k < h.steps.size(); ++k) {
      const StepRecord &a = h.steps[k - 1], &b = h.steps[k];
      if (a.odometry[1] != 0.0) continue;  // the world's modelled speed over [k-1, k]
      ++rest;
      ASSERT_EQ(b.truth[0], a.truth[0]) << "trial " << t << " step " << k;
      ASSERT_EQ(b.bound_position_sigma_m, a.bound_position_sigma_m) << "step " << k;
      ASSERT_EQ(b.estimate[0], a.estimate[0]) << "step " << k;
      ASSERT_EQ(b.sigma[0], a.sigma[0]) << "step " << k;
      ASSERT_EQ(b.measurements_used, 0) << "step " << k;
      const auto in95 = [](double nees) { return nees >= 0.000982 && nees <= 5.0239; };
      inside_held += in95(b.nees);
      inside_independent += in95(i.steps[k].nees);
      nees_held += b.nees;
      nees_independent += i.steps[k].nees;
    }
  }
  const double held_in95 = static_cast<double>(inside_held) / static_cast<double>(rest);
  const double independent_in95 = static_cast<double>(inside_independent) / static_cast<double>(rest);
  nees_held /= static_cast<double>(rest);
  nees_independent /= static_cast<double>(rest);
  std::printf("rest steps %zu over %d trials: in95 held %.3f, independent %.3f; mean NEES held "
              "%.2f, independent %.2f\n", rest, kTrials, held_in95, independent_in95, nees_held,
              nees_independent);
  EXPECT_GE(rest, static_cast<std::size_t>(kTrials) * 200);
  // Held, a rest keeps the NEES it arrived with: consistent (measured 1.01, in95 0.952, in
  // the default world of correlated sensor errors with the error states; 0.97 and 0.937 before). The
  // rests are few (about 6 per trial, so about 120 here): their mean NEES has a standard error
  // of about sqrt(2 / 120) = 0.13, hence [0.7, 1.3]. Independent, the filter is optimistic at
  // rest (measured 21.96, in95 0.776; 1.87 and 0.882 in the world of independent errors).
  EXPECT_GT(nees_held, 0.7);
  EXPECT_LT(nees_held, 1.3);
  EXPECT_GT(nees_independent, 1.4);
  EXPECT_GE(held_in95, 0.9);
  EXPECT_LT(independent_in95, held_in95);
}

// correlated_errors (the default): the world's sensors share a Gauss-Markov part of their error over position
// (rail_trial.h), as the recorded runs show. The truth is the plain world's (its stream is
// untouched), the bound rises (less information per reading), the filter that treats readings as
// independent turns optimistic there as on the recorded runs, and the EKF with the error as a
// state (sensor_error_state, the default) is not (measured, 50 trials of the gate spec's seed: nees_in95
// 0.912 independent, 0.944 with the state; the plain world 0.942).
TEST(RailSimulation, CorrelatedErrorsMakeTheIndependentFilterOptimisticAndTheStateFixesIt) {
  nlohmann::json correlated = kSimulated;
  correlated["source"]["correlated_errors"] = true;
  nlohmann::json plain_world = kSimulated;
  plain_world["source"]["correlated_errors"] = false;
  nlohmann::json off = kRailEkf;
  off["sensor_error_state"] = false;
  auto plain = Build(plain_world, off), independent = Build(correlated, off),
       with_state = Build(correlated, kRailEkf);
  ASSERT_TRUE(plain.ok() && independent.ok() && with_state.ok());
  constexpr int kCorrTrials = 20;
  double in95_i = 0.0, in95_s = 0.0, nees_i = 0.0, nees_s = 0.0;
  int bound_higher = 0;
  for (int t = 0; t < kCorrTrials; ++t) {
    RestRecorder p, i;
    const TrialOutcome op = (*plain)->Run({3, static_cast<std::uint64_t>(t)}, &p);
    const TrialOutcome oi = (*independent)->Run({3, static_cast<std::uint64_t>(t)}, &i);
    const TrialOutcome os = (*with_state)->Run({3, static_cast<std::uint64_t>(t)}, nullptr);
    ASSERT_EQ(p.steps.size(), i.steps.size());
    for (std::size_t k = 0; k < p.steps.size(); ++k)
      ASSERT_EQ(p.steps[k].truth[0], i.steps[k].truth[0]) << "trial " << t << " step " << k;
    bound_higher += oi.Get(Metric::kCrlbPositionRmse) > op.Get(Metric::kCrlbPositionRmse);
    in95_i += oi.Get(Metric::kNeesIn95) / kCorrTrials;
    in95_s += os.Get(Metric::kNeesIn95) / kCorrTrials;
    nees_i += oi.Get(Metric::kNeesMean) / kCorrTrials;
    nees_s += os.Get(Metric::kNeesMean) / kCorrTrials;
  }
  std::printf("correlated world, %d trials: nees_in95 independent %.3f, state %.3f; nees_mean "
              "%.2f, %.2f\n", kCorrTrials, in95_i, in95_s, nees_i, nees_s);
  EXPECT_EQ(bound_higher, kCorrTrials);
  EXPECT_LT(in95_i, 0.925);
  EXPECT_GE(in95_s, 0.93);
  EXPECT_GT(nees_i, 1.3);
  EXPECT_LT(nees_s, nees_i);
}

TEST(RailPointSpec, RefusesErrorStatesWithBlueOrSensorCorrelationAndCorrelatedErrorsOnARecordedRun) {
  nlohmann::json f = kRailEkf;
  f["sensor_error_state"] = true;
  f["fusion"] = "blue";
  auto p = Build(kRecorded, f);
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().where, "/filter/sensor_error_state");
  EXPECT_NE(p.error().message.find("sequential"), std::string::npos) << p.error().message;
  f.erase("fusion");
  f["sensor_correlation"] = true;
  p = Build(kRecorded, f);
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().where, "/filter/sensor_error_state");
  nlohmann::json s = kRecorded;
  s["source"]["correlated_errors"] = true;
  p = Build(s, kRailEkf);
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().where, "/scenario/source/correlated_errors");
}

}  // namespace
}  // namespace mcb
