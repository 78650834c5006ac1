// BuildPlanarPoint's filter parsing: errors name the field, the value and the rule.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "robots/planar/planar_point.h"
#include "runner/point_builder.h"
#include "support/build_context.h"

namespace mcb {
namespace {

const nlohmann::json kScenario = {
    {"robot", "planar"},
    {"source", {{"type", "recorded"},
                {"run", "enmt482/planar/data.csv"},
                {"beacons", "enmt482/planar/beacon_map.csv"}}}};

Expected<TrialRunnerPtr> Build(const nlohmann::json& filter) {
  return BuildPlanarPoint(kScenario, filter, testing::TestBuildContext());
}

TEST(PlanarPoint, RejectsAnUnknownFieldWithASuggestion) {
  auto r = Build({{"type", "particle"}, {"particels", 10}});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().where, "/filter/particels");
  EXPECT_NE(r.error().message.find("particles"), std::string::npos) << r.error().message;
}

TEST(PlanarPoint, RejectsTooManyParticlesNamingTheLimit) {
  auto r = Build({{"type", "particle"}, {"particles", 2000000}});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().where, "/filter/particles");
  EXPECT_NE(r.error().message.find("1000000"), std::string::npos) << r.error().message;
}

TEST(PlanarPoint, RejectsAnUnknownResamplingScheme) {
  auto r = Build({{"type", "particle"}, {"resampling", "sistematic"}});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().where, "/filter/resampling");
  EXPECT_NE(r.error().message.find("systematic"), std::string::npos) << r.error().message;
}

TEST(PlanarPoint, RejectsAnUnknownFilterType) {
  auto r = Build({{"type", "ukf"}});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().where, "/filter/type");
}

TEST(PlanarPoint, RejectsGlobalInitForTheEkf) {
  auto r = Build({{"type", "ekf"}, {"init", {{"type", "global"}}}});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().where, "/filter/init/type");
}

TEST(PlanarPoint, RejectsSlowAverageNotBelowFast) {
  auto r = Build({{"type", "particle"}, {"alpha_slow", 0.5}, {"alpha_fast", 0.1}});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().where, "/filter/alpha_slow");
}

TEST(PlanarPoint, AcceptsEveryDocumentedKnob) {
  auto r = Build({{"type", "particle"}, {"particles", 50}, {"init", {{"type", "pose"}, {"sigma", {0.1, 0.1, 0.05}}}},
                  {"motion_model", "odometry"}, {"alpha1", 0.001}, {"alpha4", 0.0}, {"trans_floor_m", 0.001},
                  {"range_sigma_m", 0.1}, {"use_orientation", true}, {"weighting", "closest"},
                  {"resampling", "residual"}, {"resample_threshold", 1.0}, {"recovery", "spread"},
                  {"adaptive", true}, {"min_particles", 20}, {"loglik_floor", -10.0}});
  ASSERT_TRUE(r.ok()) << Describe(r.error());
  EXPECT_TRUE((*r)->has_truth());
  const TrialOutcome o = (*r)->Run(TrialContext{1, 0}, nullptr);
  EXPECT_FALSE(o.error);
  EXPECT_GT(o.steps, 3000u);
}

}  // namespace
}  // namespace mcb
