// The bundled lab-mapping and lab-laser scenarios through the service and the CLI: a
// grid-mapping job and a laser particle-filter job submitted over HTTP succeed with their
// metrics, and each result is the one `mcbench run` writes for the same spec (timing and engine
// metadata aside).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "server_test_support.h"
#include "support/cli_runner.h"

namespace mcb::serve {
namespace {

using nlohmann::json;
using testing::InProcessServer;
using testing::IsFinishedJson;
using testing::WaitForJob;

const char* kSpec = R"({"version": 1, "name": "mapping-service", "trials": 2, "seed": 5,
  "scenario": {"robot": "planar", "source": {"type": "simulated", "path": "enmt482/planar/data.csv",
               "beacons": "enmt482/planar/beacon_map.csv", "map": "enmt482/lab-map/map.yaml",
               "laser": {"beams": 45}}},
  "filter": {"type": "grid-mapping", "pose_source": "odometry"}})";

TEST(MappingService, AGridMappingJobSucceedsOverHttpWithTheResultOfTheCli) {
  InProcessServer server;
  auto client = server.Client();
  const std::string id = testing::Submit(client, kSpec);
  ASSERT_FALSE(id.empty());
  const json job = WaitForJob(client, id, IsFinishedJson, std::chrono::seconds(300));
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  auto result = client.Get(("/v1/jobs/" + id + "/result").c_str());
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, 200);
  const json r = json::parse(result->body);
  const json& kappa = r["points"][0]["metrics"]["map_kappa"];
  ASSERT_TRUE(kappa.is_object()) << result->body.substr(0, 400);
  EXPECT_EQ(kappa["n"], 2);
  EXPECT_GT(kappa["mean"].get<double>(), -1.0);
  EXPECT_LT(kappa["mean"].get<double>(), 1.0);

  testing::TempDir dir;
  const auto spec_path = dir.path() / "spec.json", out_path = dir.path() / "result.json";
  std::ofstream(spec_path) << kSpec;
  const auto cli = mcb::testing::RunMcbench("run " + spec_path.string() + " -o " + out_path.string(), dir.path());
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  EXPECT_EQ(testing::WithoutTiming(result->body), testing::WithoutTiming(mcb::testing::Slurp(out_path)));
}

TEST(MappingService, ALabLaserJobSucceedsOverHttpWithTheResultOfTheCli) {
  const std::string spec = R"({"version": 1, "name": "laser-service", "trials": 1, "seed": 5,
    "scenario": "lab-laser", "filter": {"type": "particle", "particles": 100, "sensors": "laser",
    "recovery": "none"}})";
  InProcessServer server;
  auto client = server.Client();
  const std::string id = testing::Submit(client, spec);
  ASSERT_FALSE(id.empty());
  const json job = WaitForJob(client, id, IsFinishedJson, std::chrono::seconds(300));
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  auto result = client.Get(("/v1/jobs/" + id + "/result").c_str());
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, 200);
  const json r = json::parse(result->body);
  const json& rmse = r["points"][0]["metrics"]["position_rmse"];
  ASSERT_TRUE(rmse.is_object()) << result->body.substr(0, 400);
  EXPECT_LT(rmse["mean"].get<double>(), 0.3);  // localised (the odometry drifts metres)

  testing::TempDir dir;
  const auto spec_path = dir.path() / "spec.json", out_path = dir.path() / "result.json";
  std::ofstream(spec_path) << spec;
  const auto cli = mcb::testing::RunMcbench("run " + spec_path.string() + " -o " + out_path.string(), dir.path());
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  EXPECT_EQ(testing::WithoutTiming(result->body), testing::WithoutTiming(mcb::testing::Slurp(out_path)));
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

}  // namespace
}  // namespace mcb::serve
