// The trace plots on real traces (runner/trace.h) of a rail and a planar trial.
#include "mcb/report/trace_plots.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "engine/gate/gate_results.h"
#include "engine/report/plot_checks.h"
#include "mcb/runner/trace.h"

namespace mcb {
namespace {

using nlohmann::json;
using testing::PrimaryRows;

std::string Trace(const std::string& spec, std::size_t point, std::uint64_t trial) {
  auto root = DataRoot::Find("");
  auto catalog = ScenarioCatalog::Load(ScenarioCatalog::DefaultDir());
  EXPECT_TRUE(root.ok() && catalog.ok());
  auto plan = PlanJob(spec, *root, *catalog, JobLimits{});
  EXPECT_TRUE(plan.ok()) << (plan.ok() ? "" : Describe(plan.error()));
  auto csv = TraceTrial(*plan, point, trial);
  EXPECT_TRUE(csv.ok());
  return csv.ok() ? *csv : "";
}

const std::string& RailTrace() {
  static const std::string t = Trace(testing::RailSpec(1, "", "", 3), 0, 2);
  return t;
}

// Column `name` of a trace as numbers (NaN for empty cells).
std::vector<double> Col(const std::string& csv, const std::string& name) {
  const json doc = json::parse(*report::TraceCsvToJson(csv));
  const auto& cols = doc["columns"];
  const auto at = static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin());
  EXPECT_LT(at, cols.size()) << "no column " << name;
  std::vector<double> out;
  if (at >= cols.size()) return out;
  for (const json& row : doc["rows"]) out.push_back(row[at].is_null() ? NAN : row[at].get<double>());
  return out;
}

TEST(TracePlots, RailTraceGivesErrorWithItsTwoSigmaBandAndNeesWithTheChiSquareBand) {
  auto plots = report::TracePlots(RailTrace(), {"rail", "trial 2", std::nullopt, {}, std::nullopt});
  ASSERT_TRUE(plots.ok());
  ASSERT_EQ(plots->size(), 2U);  // no path for the rail
  for (const auto& p : *plots) testing::ExpectWellFormed(p);
  const auto& error = (*plots)[0];
  EXPECT_EQ(error.kind, "error");
  const json trace = json::parse(*report::TraceCsvToJson(RailTrace()));
  EXPECT_EQ(error.marks, trace["rows"].size());  // every rail step has truth and sigma
  const json e = json::parse(error.spec_json);
  const json& rows = *PrimaryRows(e);
  const auto& cols = trace["columns"];
  const auto col = [&](const std::string& n) {
    return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), n) - cols.begin());
  };
  const json& row10 = trace["rows"][10];
  EXPECT_NEAR(rows[10]["e"].get<double>(),
              row10[col("est_x_m")].get<double>() - row10[col("truth_x_m")].get<double>(), 1e-12);
  EXPECT_NEAR(rows[10]["hi"].get<double>(), 2 * row10[col("sigma_x_m")].get<double>(), 1e-12);
  EXPECT_EQ(e["layer"][1]["encoding"]["y"]["title"], "position error est - truth (m)");
  EXPECT_EQ(e["layer"][1]["encoding"]["x"]["title"], "time (s)");

  const auto& nees = (*plots)[1];
  EXPECT_EQ(nees.kind, "nees");
  const json n = json::parse(nees.spec_json);
  for (const json& r : *PrimaryRows(n)) {
    ASSERT_LT(r["lo"].get<double>(), r["hi"].get<double>());
    if (r["dof"] == 2) {  // chi-square(2): 2.5% and 97.5% quantiles
      EXPECT_NEAR(r["lo"].get<double>(), 0.0506356, 1e-6);
      EXPECT_NEAR(r["hi"].get<double>(), 7.377759, 1e-5);
    }
  }
}

TEST(TracePlots, TraceAsJsonKeepsEveryCellWithEmptyOnesAsNull) {
  auto j = report::TraceCsvToJson(RailTrace());
  ASSERT_TRUE(j.ok());
  const json doc = json::parse(*j);
  EXPECT_EQ(doc["columns"][0], "step");
  const std::size_t lines = static_cast<std::size_t>(std::count(RailTrace().begin(), RailTrace().end(), '\n'));
  EXPECT_EQ(doc["rows"].size(), lines - 1);
  for (const auto& row : doc["rows"]) ASSERT_EQ(row.size(), doc["columns"].size());
  EXPECT_FALSE(report::TraceCsvToJson("step,time_s\n1,abc\n").ok());
}

TEST(TracePlots, PlanarTraceAddsThePathOverTheMapWithTheBeacons) {
  const std::string spec = R"({"version": 1, "scenario": "lab-sim", "trials": 1, "seed": 2,
      "filter": {"type": "particle", "particles": 200}})";
  const std::string csv = Trace(spec, 0, 0);
  report::TraceContext ctx{"planar", "trial 0",
                           report::MapImage{"/v1/maps/lab-map.png", -25, -12.2, 15, 15}, {{1, 0.5, 1.5}, {2, 3, -1}},
                           std::nullopt};
  auto plots = report::TracePlots(csv, ctx);
  ASSERT_TRUE(plots.ok());
  ASSERT_EQ(plots->size(), 3U);
  const auto& path = (*plots)[2];
  EXPECT_EQ(path.kind, "path");
  testing::ExpectWellFormed(path);
  const json spec_json = json::parse(path.spec_json);
  EXPECT_EQ(spec_json["layer"][0]["mark"]["type"], "image");
  EXPECT_EQ(spec_json["layer"][0]["data"]["values"][0]["url"], "/v1/maps/lab-map.png");
  EXPECT_EQ(spec_json["layer"].back()["data"]["values"].size(), 2U);  // the beacons
  EXPECT_EQ(spec_json["layer"][2]["encoding"]["x"]["title"], "x (m, map frame)");
  // Planar error: the distance, against the 2-sigma radius, and the Cramer-Rao bound of the
  // simulated world as a dashed line (its own layer, after the primary one), row for row.
  const json e = json::parse((*plots)[0].spec_json);
  for (const json& r : *PrimaryRows(e)) ASSERT_GE(r["e"].get<double>(), 0.0);
  ASSERT_EQ(e["layer"].size(), 3U);
  EXPECT_EQ(e["layer"][2]["name"], "bound");
  EXPECT_EQ(e["layer"][2]["encoding"]["y"]["field"], "bound");
  const auto bound = Col(csv, "bound_position_sigma_m");
  const json& rows = *PrimaryRows(e);
  ASSERT_EQ(rows.size(), bound.size());  // every simulated step has truth and sigma
  EXPECT_EQ(e["usermeta"]["mcbench"]["series"]["bound"], bound.size());
  for (std::size_t i = 0; i < rows.size(); i += 97) {
    ASSERT_TRUE(std::isfinite(bound[i]) && bound[i] >= 0) << "step " << i;  // 0 at the given first pose
    EXPECT_NEAR(rows[i]["bound"].get<double>(), bound[i], 1e-12) << "step " << i;
  }
}

TEST(TracePlots, ARecordedRunHasNoBoundLine) {
  const std::string csv = Trace(R"({"version": 1, "scenario": "lab-recorded", "trials": 1, "seed": 1,
      "filter": {"type": "ekf"}})", 0, 0);
  auto plots = report::TracePlots(csv, {"planar", "trial 0", std::nullopt, {}, std::nullopt});
  ASSERT_TRUE(plots.ok());
  const json e = json::parse((*plots)[0].spec_json);
  EXPECT_EQ(e["layer"].size(), 2U);  // band and error only
  EXPECT_FALSE(e["usermeta"]["mcbench"].contains("series"));
  for (const json& r : *PrimaryRows(e)) ASSERT_FALSE(r.contains("bound"));
}

// Odometry alone (the trace's odom_* columns): the recorded lab loop's odometry brought into the
// map frame starts at the reference's first pose and then drifts away from it.
TEST(TracePlots, PlanarTraceCarriesTheOdometryInTheMapFrameFromTheFirstReferencePose) {
  const std::string csv = Trace(R"({"version": 1, "scenario": "lab-recorded", "trials": 1, "seed": 1,
      "filter": {"type": "ekf"}})", 0, 0);
  const auto ox = Col(csv, "odom_x_m"), oy = Col(csv, "odom_y_m"), oh = Col(csv, "odom_heading_rad");
  const auto tx = Col(csv, "truth_x_m"), ty = Col(csv, "truth_y_m"), th = Col(csv, "truth_heading_rad");
  const auto ex = Col(csv, "est_x_m");
  ASSERT_GT(ox.size(), 1000U);
  EXPECT_NEAR(ox[0], tx[0], 1e-9);  // 10 printed digits
  EXPECT_NEAR(oy[0], ty[0], 1e-9);
  EXPECT_NEAR(oh[0], th[0], 1e-9);
  double largest_gap = 0, largest_from_estimate = 0;
  for (std::size_t i = 0; i < ox.size(); ++i) {
    ASSERT_TRUE(std::isfinite(ox[i]) && std::isfinite(oy[i]) && std::isfinite(oh[i])) << "step " << i;
    if (std::isfinite(tx[i])) largest_gap = std::max(largest_gap, std::hypot(ox[i] - tx[i], oy[i] - ty[i]));
    largest_from_estimate = std::max(largest_from_estimate, std::abs(ox[i] - ex[i]));
  }
  EXPECT_GT(largest_gap, 0.1);  // the odometry drifts: it is not the reference
  EXPECT_GT(largest_from_estimate, 0.01);  // nor the filter's estimate

  // The path draws it as its own series, every step with odometry one vertex.
  report::TraceContext ctx{"planar", "trial 0", std::nullopt, {{1, 0.5, 1.5}}, std::nullopt};
  auto plots = report::TracePlots(csv, ctx);
  ASSERT_TRUE(plots.ok());
  const json path = json::parse((*plots)[2].spec_json);
  const json* odometry = nullptr;
  for (const json& layer : path["layer"])
    if (layer.value("name", "") == "odometry") odometry = &layer;
  ASSERT_NE(odometry, nullptr);
  const json& rows = (*odometry)["data"]["values"];
  ASSERT_EQ(rows.size(), ox.size());
  EXPECT_DOUBLE_EQ(rows[500]["x"].get<double>(), ox[500]);
  EXPECT_DOUBLE_EQ(rows[500]["y"].get<double>(), oy[500]);
  EXPECT_EQ(rows[500]["series"], "odometry");
  const json& series = path["usermeta"]["mcbench"]["series"];
  EXPECT_EQ(series["odometry"].get<std::size_t>(), ox.size());
  EXPECT_EQ(series["beacons"].get<std::size_t>(), 1U);
  std::size_t with_truth = 0;
  for (double v : tx) with_truth += std::isfinite(v) ? 1 : 0;
  EXPECT_EQ(series["reference"].get<std::size_t>(), with_truth);
  EXPECT_EQ(path["layer"][1]["encoding"]["color"]["scale"]["domain"][2], "odometry");
}

// The rail has no odometry sensor: odom_x_m is the motion model's speed of the commands
// (odom_v_mps) integrated from the first reference position.
TEST(TracePlots, RailTraceCarriesTheCommandsDeadReckonedFromTheFirstPosition) {
  const auto t = Col(RailTrace(), "time_s"), ox = Col(RailTrace(), "odom_x_m"), ov = Col(RailTrace(), "odom_v_mps");
  const auto tx = Col(RailTrace(), "truth_x_m");
  ASSERT_GT(ox.size(), 100U);
  EXPECT_NEAR(ox[0], tx[0], 1e-9);
  double moved = 0;
  for (std::size_t k = 1; k < ox.size(); ++k) {
    // 10 printed digits: time_s near 400 s keeps 7 decimals, so dt is good to about 1e-7 s.
    ASSERT_NEAR(ox[k], ox[k - 1] + (t[k] - t[k - 1]) * ov[k - 1], 2e-7) << "step " << k;
    moved = std::max(moved, std::abs(ox[k] - ox[0]));
  }
  EXPECT_GT(moved, 0.1);  // the robot drives
}

// A grid-mapping trial's built map: pooled k x k blocks (k = ceil(max(w, h) / 160)) showing
// their largest probability, unobserved blocks left out; a trial without a covariance has no
// error or NEES plot (they would be empty).
TEST(TracePlots, AGridMappingTraceShowsItsBuiltMapAsPooledBlocks) {
  const std::string spec = R"({"version": 1, "trials": 1, "seed": 2,
      "scenario": {"robot": "planar", "source": {"type": "simulated", "path": "enmt482/planar/data.csv",
                   "beacons": "enmt482/planar/beacon_map.csv", "map": "enmt482/lab-map/map.yaml",
                   "laser": {"beams": 30}}},
      "filter": {"type": "grid-mapping", "pose_source": "truth"}})";
  const std::string csv = Trace(spec, 0, 0);
  TrialMap m;
  m.width = 330;  // k = 3: blocks of columns 0-2, 3-5, ... and a last one of 0 (330 = 3 * 110)
  m.height = 7;   // rows 0-2, 3-5 and 6
  m.resolution_m = 0.1;
  m.origin_x_m = -1.0;
  m.origin_y_m = 2.0;
  m.probability.assign(static_cast<std::size_t>(m.width * m.height), 0.5);
  m.probability[0] = 0.2;                            // block (0, 0): p 0.2 and 0.9 -> 0.9
  m.probability[2 * 330 + 2] = 0.9;
  m.probability[6 * 330 + 329] = 0.1;                // block (109, 2): the last row, 0.1
  report::TraceContext ctx{"planar", "trial 0", std::nullopt, {}, m};
  auto plots = report::TracePlots(csv, ctx);
  ASSERT_TRUE(plots.ok()) << Describe(plots.error());
  std::vector<std::string> kinds;
  for (const auto& p : *plots) kinds.push_back(p.kind);
  EXPECT_EQ(kinds, (std::vector<std::string>{"path", "map"}));  // truth as the pose: no sigma, no NEES
  const report::Plot& map = plots->back();
  EXPECT_EQ(map.marks, 2U);
  const json spec_json = json::parse(map.spec_json);
  EXPECT_EQ(spec_json["usermeta"]["mcbench"]["block_cells"], 3);
  const json& cells = spec_json["layer"][0]["data"]["values"];
  ASSERT_EQ(cells.size(), 2U);
  EXPECT_DOUBLE_EQ(cells[0]["p"].get<double>(), 0.9);
  EXPECT_NEAR(cells[0]["x"].get<double>(), -1.0, 1e-12);
  EXPECT_NEAR(cells[0]["x2"].get<double>(), -0.7, 1e-12);
  EXPECT_NEAR(cells[0]["y"].get<double>(), 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(cells[1]["p"].get<double>(), 0.1);
  EXPECT_NEAR(cells[1]["x"].get<double>(), -1.0 + 327 * 0.1, 1e-9);
  EXPECT_NEAR(cells[1]["y"].get<double>(), 2.0 + 6 * 0.1, 1e-9);
}

}  // namespace
}  // namespace mcb
