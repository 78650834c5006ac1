// The bundled lab-mapping and lab-laser scenarios through the service and the CLI: a
// grid-mapping job, an rbpf-slam job and a laser particle-filter job submitted over HTTP succeed with their
// metrics, and each result is the one `mcbench run` writes for the same spec (timing and engine
// metadata aside).
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "mcb/core/data_root.h"
#include "mcb/robots/planar/occupancy_grid.h"
#include "mcb/stats/map_metrics.h"
#include "server_test_support.h"
#include "support/cli_runner.h"

namespace mcb::serve {
namespace {

using nlohmann::json;
using testing::InProcessServer;

const char* kSpec = R"({"version": 1, "name": "mapping-service", "trials": 2, "seed": 5,
  "scenario": {"robot": "planar", "source": {"type": "simulated", "path": "enmt482/planar/data.csv",
               "beacons": "enmt482/planar/beacon_map.csv", "map": "enmt482/lab-map/map.yaml",
               "laser": {"beams": 45}}},
  "filter": {"type": "grid-mapping", "pose_source": "odometry"}})";

// Runs SPEC as a job over HTTP (it must succeed), hands its result to CHECK, and expects the
// result `mcbench run` writes for the same spec to be the same document (timing aside).
void ExpectTheServiceResultIsTheClis(const std::string& spec, const std::function<void(const json&)>& check) {
  InProcessServer server;
  auto client = server.Client();
  const std::string id = testing::SubmitAndFinish(client, spec);
  auto result = client.Get(("/v1/jobs/" + id + "/result").c_str());
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, 200);
  check(json::parse(result->body));

  testing::TempDir dir;
  const auto spec_path = dir.path() / "spec.json", out_path = dir.path() / "result.json";
  std::ofstream(spec_path) << spec;
  const auto cli = mcb::testing::RunMcbench("run " + spec_path.string() + " -o " + out_path.string(), dir.path());
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  EXPECT_EQ(testing::WithoutTiming(result->body), testing::WithoutTiming(mcb::testing::Slurp(out_path)));
}

TEST(MappingService, AGridMappingJobSucceedsOverHttpWithTheResultOfTheCli) {
  ExpectTheServiceResultIsTheClis(kSpec, [](const json& r) {
    const json& kappa = r["points"][0]["metrics"]["map_kappa"];
    ASSERT_TRUE(kappa.is_object()) << r.dump().substr(0, 400);
    EXPECT_EQ(kappa["n"], 2);
    EXPECT_GT(kappa["mean"].get<double>(), -1.0);
    EXPECT_LT(kappa["mean"].get<double>(), 1.0);
  });
}

TEST(MappingService, ALabLaserJobSucceedsOverHttpWithTheResultOfTheCli) {
  const std::string spec = R"({"version": 1, "name": "laser-service", "trials": 1, "seed": 5,
    "scenario": "lab-laser", "filter": {"type": "particle", "particles": 100, "sensors": "laser",
    "recovery": "none"}})";
  ExpectTheServiceResultIsTheClis(spec, [](const json& r) {
    const json& rmse = r["points"][0]["metrics"]["position_rmse"];
    ASSERT_TRUE(rmse.is_object()) << r.dump().substr(0, 400);
    EXPECT_LT(rmse["mean"].get<double>(), 0.3);  // localised (the odometry drifts metres)
  });
}

TEST(MappingService, AnRbpfSlamJobSucceedsOverHttpWithTheResultOfTheCli) {
  const std::string spec = R"({"version": 1, "name": "slam-service", "trials": 1, "seed": 5,
    "scenario": {"robot": "planar", "source": {"type": "simulated", "path": "enmt482/planar/data.csv",
                 "beacons": "enmt482/planar/beacon_map.csv", "map": "enmt482/lab-map/map.yaml",
                 "laser": {"beams": 45}}},
    "filter": {"type": "rbpf-slam", "particles": 5}})";
  ExpectTheServiceResultIsTheClis(spec, [](const json& r) {
    const json& m = r["points"][0]["metrics"];
    ASSERT_TRUE(m["map_kappa"].is_object()) << r.dump().substr(0, 400);
    ASSERT_TRUE(m["relation_error_m"].is_object()) << r.dump().substr(0, 400);
    EXPECT_EQ(m["map_kappa"]["n"], 1);
    EXPECT_GT(m["map_coverage"]["mean"].get<double>(), 0.3);  // a real part of the lab mapped
    EXPECT_GT(m["relation_error_m"]["mean"].get<double>(), 0.0);
  });
}

TEST(MappingService, ALaserFilterOnASourceWithoutALaserIs422NamingItsSensors) {
  InProcessServer server;
  auto client = server.Client();
  auto res = testing::PostJob(client, R"({"version": 1, "name": "x", "trials": 1, "seed": 5,
    "scenario": "lab-sim", "filter": {"type": "particle", "sensors": "laser"}})");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 422) << res->body;
  EXPECT_EQ(json::parse(res->body)["error"]["field"], "/filter/sensors") << res->body;
}

TEST(MappingService, ABadLaserFieldIs422NamingIt) {
  InProcessServer server;
  auto client = server.Client();
  std::string spec = kSpec;
  spec.replace(spec.find("\"beams\": 45"), 11, "\"beams\": -3");
  auto res = testing::PostJob(client, spec);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 422) << res->body;
  EXPECT_EQ(json::parse(res->body)["error"]["field"], "/scenario/source/laser/beams") << res->body;
}

// `mcbench trace --map`: the trial's built map as a map_server PGM + YAML pair. Read back with
// the map_server reader the lab map itself is read with, its cells' classes give exactly the
// trial's map metrics against the lab map (coverage, accuracy, kappa: they depend on the classes
// only), and the YAML places it on the lab map's grid.
TEST(MappingTrace, TheTrialsMapIsWrittenAsAPgmAndYamlPairThatReadsBackToItsMetrics) {
  const std::string spec = R"({"version": 1, "name": "trace-map", "trials": 1, "seed": 5,
    "scenario": {"robot": "planar", "source": {"type": "simulated", "path": "enmt482/planar/data.csv",
                 "beacons": "enmt482/planar/beacon_map.csv", "map": "enmt482/lab-map/map.yaml",
                 "laser": {"beams": 45}}},
    "sweep": {"method": "list", "points": [{"filter.type": "grid-mapping"},
                                           {"filter": {"type": "particle", "particles": 50}}]},
    "filter": {"type": "grid-mapping", "pose_source": "odometry"}})";
  testing::TempDir dir;
  const auto spec_path = dir.path() / "spec.json";
  std::ofstream(spec_path) << spec;
  const auto run = mcb::testing::RunMcbench("run " + spec_path.string() + " -o " + (dir.path() / "r.json").string() + " --quiet",
                                            dir.path());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json metrics = json::parse(mcb::testing::Slurp(dir.path() / "r.json"))["points"][0]["metrics"];
  const auto trace = mcb::testing::RunMcbench("trace " + spec_path.string() + " --trial 0 -o " +
                                                  (dir.path() / "t.csv").string() + " --map " +
                                                  (dir.path() / "built.pgm").string(),
                                              dir.path());
  ASSERT_EQ(trace.exit_code, 0) << trace.err;
  const std::string yaml = mcb::testing::Slurp(dir.path() / "built.yaml");
  EXPECT_NE(yaml.find("image: built.pgm\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("mode: trinary\n"), std::string::npos) << yaml;
  auto built = ReadOccupancyGrid(dir.path() / "built.yaml", "built.yaml");
  ASSERT_TRUE(built.ok()) << Describe(built.error());
  auto root = DataRoot::Find("");
  ASSERT_TRUE(root.ok());
  auto lab = ReadOccupancyGrid(root->dir() / "enmt482/lab-map/map.yaml", "map.yaml");
  ASSERT_TRUE(lab.ok()) << Describe(lab.error());
  ASSERT_EQ(built->width(), lab->width());
  ASSERT_EQ(built->height(), lab->height());
  EXPECT_EQ(built->resolution_m(), lab->resolution_m());
  EXPECT_NEAR(built->origin_x_m(), lab->origin_x_m(), 1e-9);
  EXPECT_NEAR(built->origin_y_m(), lab->origin_y_m(), 1e-9);
  std::vector<MapCell> truth;
  std::vector<double> p;
  std::size_t occupied = 0, free = 0;
  for (std::size_t i = 0; i < lab->cells().size(); ++i) {
    const auto t = lab->cells()[i], b = built->cells()[i];
    truth.push_back(t == OccupancyGrid::Cell::kFree ? MapCell::kFree
                    : t == OccupancyGrid::Cell::kOccupied ? MapCell::kOccupied : MapCell::kUnknown);
    p.push_back(b == OccupancyGrid::Cell::kFree ? 0.0 : b == OccupancyGrid::Cell::kOccupied ? 1.0 : 0.5);
    occupied += b == OccupancyGrid::Cell::kOccupied;
    free += b == OccupancyGrid::Cell::kFree;
  }
  EXPECT_GT(occupied, 500u);
  EXPECT_GT(free, 5000u);
  const MapScores s = CompareMaps(truth, p, lab->width(), lab->height(), lab->resolution_m(), MapThresholds{});
  EXPECT_DOUBLE_EQ(s.coverage, metrics["map_coverage"]["mean"].get<double>());
  EXPECT_DOUBLE_EQ(s.accuracy, metrics["map_accuracy"]["mean"].get<double>());
  EXPECT_DOUBLE_EQ(s.kappa, metrics["map_kappa"]["mean"].get<double>());

  // A point whose filter builds no map: exit 2, naming why.
  const auto no_map = mcb::testing::RunMcbench("trace " + spec_path.string() + " --trial 0 --point 1 -o " +
                                                   (dir.path() / "t1.csv").string() + " --map " +
                                                   (dir.path() / "none.pgm").string(),
                                               dir.path());
  EXPECT_EQ(no_map.exit_code, 2);
  EXPECT_NE(no_map.err.find("builds no map"), std::string::npos) << no_map.err;
}

}  // namespace
}  // namespace mcb::serve
