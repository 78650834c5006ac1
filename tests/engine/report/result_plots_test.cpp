// The result plot builders on real results: small rail-sim EKF sweeps run through the engine.
#include "mcb/report/result_plots.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "engine/gate/gate_results.h"
#include "engine/report/plot_checks.h"

namespace mcb {
namespace {

using nlohmann::json;
using testing::OfKind;
using testing::PrimaryRows;

// 3 sigma_scale values (numeric) x 2 fusion schemes (categorical), 4 trials each: 6 points.
const std::string& GridResult() {
  return testing::ResultText(testing::RailSpec(
      5, "", R"(, "sweep": {"method": "grid", "parameters": {
          "filter.sigma_scale": {"values": [0.5, 1, 2]},
          "filter.fusion": {"values": ["sequential", "blue"]}}})", 4));
}

std::vector<report::Plot> PlotsOf(const std::string& result) {
  auto plots = report::ResultPlots(result, "result.json");
  EXPECT_TRUE(plots.ok()) << (plots.ok() ? "" : Describe(plots.error()));
  return plots.ok() ? *plots : std::vector<report::Plot>{};
}

TEST(ResultPlots, EveryPlotIsAVegaLiteSpecWhosePrimaryLayerHoldsItsMarks) {
  const auto plots = PlotsOf(GridResult());
  ASSERT_FALSE(plots.empty());
  std::set<std::string> names;
  for (const auto& p : plots) {
    testing::ExpectWellFormed(p);
    EXPECT_TRUE(names.insert(p.name).second) << "duplicate " << p.name;
    EXPECT_EQ(p.name.find('/'), std::string::npos);
  }
}

// The Job page filters plots by metric (web/plot_filter.js): every plot of a metric says which,
// in the listing and in the spec; timing plots have none.
TEST(ResultPlots, EveryMetricPlotNamesItsMetricAndTheListingCarriesIt) {
  const auto plots = PlotsOf(GridResult());
  const json result = json::parse(GridResult());
  std::set<std::string> metrics;
  for (const auto& [name, m] : result["points"][0]["metrics"].items()) metrics.insert(name);
  std::set<std::string> tagged;
  for (const auto& p : plots) {
    SCOPED_TRACE(p.name);
    if (p.kind == "timing") {
      EXPECT_EQ(p.metric, "");
      continue;
    }
    EXPECT_EQ(metrics.count(p.metric), 1U);
    EXPECT_EQ(p.name.rfind(p.kind + "-" + p.metric, 0), 0U);
    tagged.insert(p.metric);
  }
  EXPECT_EQ(tagged, metrics);  // every metric has plots
  const json index = json::parse(report::PlotIndexJson(plots, "/v1/jobs/x/plots/"));
  ASSERT_EQ(index["plots"].size(), plots.size());
  for (std::size_t i = 0; i < plots.size(); ++i) {
    EXPECT_EQ(index["plots"][i].value("metric", ""), plots[i].metric);
    EXPECT_EQ(index["plots"][i].contains("metric"), !plots[i].metric.empty());
  }
}

TEST(ResultPlots, BandPlotShowsEachPointOfANumericParameterWithItsIntervalAndUnit) {
  const auto plots = PlotsOf(GridResult());
  const report::Plot* band = report::FindPlot(plots, "band-position_rmse-filter.sigma_scale");
  ASSERT_NE(band, nullptr);
  EXPECT_EQ(band->marks, 6U);  // one point per sweep point
  const json spec = json::parse(band->spec_json);
  const json& rows = *PrimaryRows(spec);
  const json result = json::parse(GridResult());
  for (const json& r : rows) {
    const json& m = result["points"][r["point"].get<int>()]["metrics"]["position_rmse"];
    EXPECT_DOUBLE_EQ(r["mean"].get<double>(), m["mean"].get<double>());
    EXPECT_DOUBLE_EQ(r["lo"].get<double>(), m["ci95"][0].get<double>());
    EXPECT_DOUBLE_EQ(r["hi"].get<double>(), m["ci95"][1].get<double>());
    EXPECT_LE(r["lo"].get<double>(), r["hi"].get<double>());
  }
  // One series per fusion scheme, the band as an area between lo and hi.
  std::set<std::string> series;
  for (const json& r : rows) series.insert(r["series"].get<std::string>());
  EXPECT_EQ(series, (std::set<std::string>{"filter.fusion=sequential", "filter.fusion=blue"}));
  EXPECT_EQ(spec["layer"][0]["mark"]["type"], "area");
  EXPECT_EQ(spec["layer"][0]["encoding"]["y2"]["field"], "hi");
  EXPECT_EQ(spec["layer"][2]["encoding"]["y"]["title"], "position_rmse (m)");
  EXPECT_EQ(spec["layer"][2]["encoding"]["x"]["title"], "filter.sigma_scale");
}

TEST(ResultPlots, CategoricalParameterGetsErrorBarsAndTheGridAHeatmap) {
  const auto plots = PlotsOf(GridResult());
  const report::Plot* bars = report::FindPlot(plots, "errorbar-nees_mean-filter.fusion");
  ASSERT_NE(bars, nullptr);
  EXPECT_EQ(bars->marks, 6U);
  const json spec = json::parse(bars->spec_json);
  EXPECT_EQ(spec["layer"][1]["encoding"]["y"]["title"], "nees_mean (per dof)");
  EXPECT_EQ(spec["layer"][1]["encoding"]["xOffset"]["field"], "series");
  const report::Plot* heat = report::FindPlot(plots, "heatmap-position_rmse");
  ASSERT_NE(heat, nullptr);
  EXPECT_EQ(heat->marks, 6U);
  const json h = json::parse(heat->spec_json);
  EXPECT_EQ(h["layer"][0]["mark"]["type"], "rect");
  EXPECT_EQ(h["layer"][0]["encoding"]["color"]["title"], "position_rmse (m)");
  // No band along a categorical parameter, no errorbar along a numeric one.
  EXPECT_EQ(report::FindPlot(plots, "band-position_rmse-filter.fusion"), nullptr);
  EXPECT_EQ(report::FindPlot(plots, "errorbar-position_rmse-filter.sigma_scale"), nullptr);
}

TEST(ResultPlots, ForestShowsEveryPointsPairedDifferenceToTheReference) {
  const auto plots = PlotsOf(GridResult());
  const report::Plot* forest = report::FindPlot(plots, "forest-position_rmse");
  ASSERT_NE(forest, nullptr);
  EXPECT_EQ(forest->marks, 5U);  // every point but the reference
  const json rows = *PrimaryRows(json::parse(forest->spec_json));
  const json result = json::parse(GridResult());
  for (const json& r : rows) {
    EXPECT_NE(r["point"], 0);
    const json& d = result["points"][r["point"].get<int>()]["paired"]["position_rmse"];
    EXPECT_DOUBLE_EQ(r["delta"].get<double>(), d["mean"].get<double>());
  }
}

TEST(ResultPlots, DistributionHasEveryTrialValueAndTimingEveryPoint) {
  const auto plots = PlotsOf(GridResult());
  const report::Plot* dist = report::FindPlot(plots, "distribution-position_rmse");
  ASSERT_NE(dist, nullptr);
  EXPECT_EQ(dist->marks, 24U);  // 6 points x 4 trials
  const json rows = *PrimaryRows(json::parse(dist->spec_json));
  const json result = json::parse(GridResult());
  EXPECT_DOUBLE_EQ(rows[5]["value"].get<double>(),
                   result["points"][1]["per_trial"]["position_rmse"][1].get<double>());
  const report::Plot* timing = report::FindPlot(plots, "timing-trials_per_s");
  ASSERT_NE(timing, nullptr);
  EXPECT_EQ(timing->marks, 6U);
  EXPECT_EQ(report::FindPlot(plots, "timing-particle_steps_per_s"), nullptr);  // an EKF
}

TEST(ResultPlots, JobWithoutSweepGetsDistributionsAndTimingOnly) {
  const auto plots = PlotsOf(testing::ResultText(testing::RailSpec(2, "", "", 6)));
  ASSERT_FALSE(plots.empty());
  for (const auto& p : plots) {
    EXPECT_TRUE(p.kind == "distribution" || p.kind == "timing") << p.name;
    testing::ExpectWellFormed(p);
  }
  EXPECT_EQ(report::FindPlot(plots, "distribution-position_rmse")->marks, 6U);
}

TEST(ResultPlots, OatSweepGetsATornadoOfItsDeltas) {
  const auto plots = PlotsOf(testing::ResultText(testing::RailSpec(
      3, "", R"(, "sweep": {"method": "oat", "center": {"filter.sigma_scale": 1, "filter.gate_probability": 0.99},
          "parameters": {"filter.sigma_scale": {"values": [0.5, 1, 2]},
                         "filter.gate_probability": {"values": [0.9, 0.99]}}})", 3)));
  const auto tornados = OfKind(plots, "tornado");
  ASSERT_FALSE(tornados.empty());
  const report::Plot* t = report::FindPlot(plots, "tornado-position_rmse");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->marks, 3U);  // sigma_scale 0.5 and 2, gate_probability 0.9
  testing::ExpectWellFormed(*t);
  EXPECT_TRUE(OfKind(plots, "band").empty());
}

TEST(ResultPlots, MorrisSweepGetsMuStarAgainstSigmaPerParameter) {
  const auto plots = PlotsOf(testing::ResultText(testing::RailSpec(
      4, "", R"(, "sweep": {"method": "morris", "trajectories": 3, "levels": 4,
          "parameters": {"filter.sigma_scale": {"min": 0.5, "max": 2},
                         "filter.gate_probability": {"min": 0.9, "max": 0.999}}})", 2)));
  const report::Plot* m = report::FindPlot(plots, "morris-position_rmse");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->marks, 2U);
  testing::ExpectWellFormed(*m);
  const json spec = json::parse(m->spec_json);
  EXPECT_EQ(spec["layer"][1]["encoding"]["x"]["title"], "mu* (m per unit range)");
}

TEST(ResultPlots, TextThatIsNotAResultIsAnErrorNamingTheFile) {
  auto bad = report::ResultPlots("{\"points\": 3}", "mine.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().where, "mine.json");
  EXPECT_FALSE(report::ResultPlots("not json", "x.json").ok());
}

}  // namespace
}  // namespace mcb
