#include "runner/sweep.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace mcb {
namespace {

using nlohmann::json;

const json kScenario = json::parse(R"({"robot": "rail", "source": {"type": "recorded"}})");
const json kFilter = json::parse(R"({"type": "particle", "particles": 100})");

Expected<SweepExpansion> Expand(const std::string& sweep, std::int64_t max_points = 1000) {
  return ExpandSweep(json::parse(R"({"sweep": )" + sweep + "}"), kScenario, kFilter, 42, max_points);
}

TEST(Sweep, NoSweepIsOnePointWithTheSpecAsIs) {
  auto e = ExpandSweep(json::object(), kScenario, kFilter, 1, 10);
  ASSERT_TRUE(e.ok());
  ASSERT_EQ(e->points.size(), 1u);
  EXPECT_TRUE(e->points[0].params.empty());
  EXPECT_EQ(e->points[0].filter, kFilter);
}

TEST(Sweep, ListPointMayReplaceTheWholeFilterOrScenarioBesideDottedPaths) {
  auto e = Expand(R"({"method": "list", "points": [{"filter.particles": 300},
      {"filter": {"type": "ekf", "gate_nis": 9}},
      {"filter": {"type": "particle"}, "filter.particles": 50, "scenario": {"robot": "planar"}}]})");
  ASSERT_TRUE(e.ok()) << Describe(e.error());
  ASSERT_EQ(e->points.size(), 3u);
  EXPECT_EQ(e->points[0].filter, json::parse(R"({"type": "particle", "particles": 300})"));
  EXPECT_EQ(e->points[1].filter, json::parse(R"({"type": "ekf", "gate_nis": 9})"));  // nothing of the base
  EXPECT_EQ(e->points[1].scenario, kScenario);
  ASSERT_EQ(e->points[1].params.size(), 1u);
  EXPECT_EQ(e->points[1].params[0].first, "filter");
  EXPECT_EQ(json::parse(e->points[1].params[0].second), e->points[1].filter);
  EXPECT_EQ(e->points[1].origin, "/sweep/points/1");
  // The whole object first, then the dotted path below it.
  EXPECT_EQ(e->points[2].filter, json::parse(R"({"type": "particle", "particles": 50})"));
  EXPECT_EQ(e->points[2].scenario, json::parse(R"({"robot": "planar"})"));
}

TEST(Sweep, ListPointWholeFilterMustBeAnObject) {
  auto e = Expand(R"({"method": "list", "points": [{"filter": ["ekf"]}]})");
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error().where, "/sweep/points/0/filter");
  EXPECT_NE(e.error().message.find("whole filter object"), std::string::npos) << e.error().message;
}

TEST(Sweep, GridIsTheCartesianProductFirstParameterSlowest) {
  auto e = Expand(R"({"method": "grid", "parameters": {
      "filter.particles": {"values": [100, 1000]},
      "filter.resampling": {"values": ["systematic", "multinomial", "residual"]}}})");
  ASSERT_TRUE(e.ok()) << Describe(e.error());
  ASSERT_EQ(e->points.size(), 6u);
  EXPECT_EQ(e->points[0].filter["particles"], 100);
  EXPECT_EQ(e->points[0].filter["resampling"], "systematic");
  EXPECT_EQ(e->points[1].filter["resampling"], "multinomial");
  EXPECT_EQ(e->points[3].filter["particles"], 1000);
  EXPECT_EQ(e->points[3].params[0].first, "filter.particles");
  EXPECT_EQ(e->points[3].params[0].second, "1000");
}

TEST(Sweep, NestedPathsCreateObjectsOnTheWay) {
  auto e = Expand(R"({"method": "grid", "parameters": {"scenario.source.range_sigma": {"values": [0.1]},
                                                      "filter.init.type": {"values": ["global"]}}})");
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(e->points[0].scenario["source"]["range_sigma"], 0.1);
  EXPECT_EQ(e->points[0].scenario["source"]["type"], "recorded");
  EXPECT_EQ(e->points[0].filter["init"]["type"], "global");
}

TEST(Sweep, LatinHypercubePutsOneSampleInEveryStratum) {
  auto e = Expand(R"({"method": "latin", "samples": 10, "parameters": {
      "filter.a": {"min": 0.0, "max": 1.0}, "filter.b": {"min": 1.0, "max": 1000.0, "scale": "log"}}})");
  ASSERT_TRUE(e.ok()) << Describe(e.error());
  ASSERT_EQ(e->points.size(), 10u);
  std::set<int> strata_a, strata_b;
  for (const auto& p : e->points) {
    strata_a.insert(static_cast<int>(p.filter["a"].get<double>() * 10));
    strata_b.insert(static_cast<int>(std::log10(p.filter["b"].get<double>()) / 3.0 * 10));
  }
  EXPECT_EQ(strata_a.size(), 10u);
  EXPECT_EQ(strata_b.size(), 10u);
}

TEST(Sweep, IntegerRangesStayIntegersAndRandomIsSeeded) {
  const std::string s = R"({"method": "random", "samples": 20, "parameters": {
      "filter.particles": {"min": 100, "max": 10000, "scale": "log"}}})";
  auto a = Expand(s), b = Expand(s);
  ASSERT_TRUE(a.ok());
  for (std::size_t i = 0; i < a->points.size(); ++i) {
    const json& v = a->points[i].filter["particles"];
    EXPECT_TRUE(v.is_number_integer());
    EXPECT_GE(v.get<int>(), 100);
    EXPECT_LE(v.get<int>(), 10000);
    EXPECT_EQ(v, b->points[i].filter["particles"]);
  }
}

TEST(Sweep, ListTakesExplicitPoints) {
  auto e = Expand(R"({"method": "list", "points": [{"filter.particles": 10}, {"filter.particles": 20,
                     "filter.recovery": "augmented"}]})");
  ASSERT_TRUE(e.ok()) << Describe(e.error());
  ASSERT_EQ(e->points.size(), 2u);
  EXPECT_EQ(e->points[1].filter["recovery"], "augmented");
  EXPECT_EQ(e->points[1].params.size(), 2u);
}

TEST(Sweep, ErrorsNameTheSweepField) {
  struct Case { std::string sweep, where, says; };
  const Case cases[] = {
      {R"({"method": "grdi", "parameters": {}})", "/sweep/method", "did you mean \"grid\"?"},
      {R"({"method": "grid", "parameters": {"particles": {"values": [1]}}})",
       "/sweep/parameters/particles", "must start with \"filter.\" or \"scenario.\""},
      {R"({"method": "grid", "parameters": {"filter.x": {"values": []}}})",
       "/sweep/parameters/filter.x/values", "non-empty"},
      {R"({"method": "random", "samples": 5, "parameters": {"filter.x": {"min": 0, "max": 1, "scale": "log"}}})",
       "/sweep/parameters/filter.x/min", "log scale needs min > 0"},
      {R"({"method": "latin", "parameters": {"filter.x": {"min": 0, "max": 1}}})", "/sweep/samples",
       "needs \"samples\""},
      {R"({"method": "grid", "parameters": {"filter.x": {"min": 0, "max": 1}}})", "/sweep/parameters/filter.x",
       "needs \"steps\""},
      {R"({"method": "grid", "parameters": {"filter.x": {"values": [1, 2, 3]}, "filter.y": {"values": [1, 2, 3]}}})",
       "/sweep/parameters", "more than 5 points"},
      {R"({"method": "grid", "parameters": {"filter.x": {"valuse": [1]}}})", "/sweep/parameters/filter.x/valuse",
       "did you mean \"values\"?"},
  };
  for (const Case& c : cases) {
    auto e = Expand(c.sweep, /*max_points=*/5);
    ASSERT_FALSE(e.ok()) << c.sweep;
    EXPECT_EQ(e.error().where, c.where) << c.sweep;
    EXPECT_NE(e.error().message.find(c.says), std::string::npos) << e.error().message;
  }
}

}  // namespace
}  // namespace mcb
