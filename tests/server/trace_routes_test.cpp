// Traces on demand over real HTTP: the same content as `mcbench trace`, checked indices, the
// trace plots, the lab map as PNG, and a crashing plugin that cannot take the service down.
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
using testing::Submit;
using testing::TempDir;
using testing::WaitForJob;

const std::string kRailSweep = R"({"version": 1, "name": "trace", "scenario": "rail-sim", "trials": 3,
    "seed": 9, "filter": {"type": "ekf"},
    "sweep": {"method": "grid", "parameters": {"filter.sigma_scale": {"values": [0.5, 2]}}}})";

TEST(TraceRoutes, TraceIsWhatMcbenchTraceWritesAsCsvAndAsJson) {
  InProcessServer server;
  auto client = server.Client();
  const std::string id = testing::SubmitAndFinish(client, kRailSweep);
  auto csv = client.Get("/v1/jobs/" + id + "/trace?point=1&trial=2&format=csv");
  ASSERT_TRUE(csv);
  ASSERT_EQ(csv->status, 200) << csv->body;
  EXPECT_EQ(csv->get_header_value("Content-Type"), "text/csv");
  TempDir dir;
  std::ofstream(dir.path() / "spec.json") << kRailSweep;
  const auto cli = mcb::testing::RunMcbench(
      "trace " + (dir.path() / "spec.json").string() + " --point 1 --trial 2 -o " + (dir.path() / "t.csv").string(),
      dir.path());
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  EXPECT_EQ(csv->body, mcb::testing::Slurp(dir.path() / "t.csv"));

  auto j = client.Get("/v1/jobs/" + id + "/trace?point=1&trial=2");
  ASSERT_TRUE(j);
  ASSERT_EQ(j->status, 200);
  const json doc = json::parse(j->body);
  EXPECT_EQ(doc["columns"][0], "step");
  EXPECT_EQ(doc["rows"].size(), static_cast<std::size_t>(std::count(csv->body.begin(), csv->body.end(), '\n')) - 1);
}

TEST(TraceRoutes, BadPointTrialOrFormatIs400NamingTheField) {
  InProcessServer server;
  auto client = server.Client();
  const std::string id = testing::SubmitAndFinish(client, kRailSweep);
  const std::pair<const char*, const char*> cases[] = {
      {"point=2&trial=0", "point"}, {"point=0&trial=3", "trial"}, {"trial=0", "point"},
      {"point=0", "trial"},         {"point=x&trial=0", "point"}, {"point=0&trial=-1", "trial"},
      {"point=0&trial=0&format=xml", "format"}};
  for (const auto& [query, field] : cases) {
    auto res = client.Get("/v1/jobs/" + id + "/trace?" + query);
    ASSERT_TRUE(res) << query;
    EXPECT_EQ(res->status, 400) << query;
    const json err = json::parse(res->body)["error"];
    EXPECT_EQ(err["field"], field) << query;
    EXPECT_FALSE(err["message"].get<std::string>().empty());
  }
  EXPECT_NE(json::parse(client.Get("/v1/jobs/" + id + "/trace?point=2&trial=0")->body)["error"]["message"]
                .get<std::string>().find("2 point(s), 0..1"), std::string::npos);
  EXPECT_EQ(client.Get("/v1/jobs/nope/trace?point=0&trial=0")->status, 404);
}

TEST(TraceRoutes, RailTracePlotsAreErrorAndNees) {
  InProcessServer server;
  auto client = server.Client();
  const std::string id = testing::SubmitAndFinish(client, kRailSweep);
  auto res = client.Get("/v1/jobs/" + id + "/trace/plots?point=0&trial=1");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  const json plots = json::parse(res->body)["plots"];
  ASSERT_EQ(plots.size(), 2U);
  EXPECT_EQ(plots[0]["name"], "error");
  EXPECT_EQ(plots[1]["name"], "nees");
  for (const auto& p : plots) {
    EXPECT_GT(p["marks"].get<int>(), 100);
    EXPECT_EQ(p["spec"]["usermeta"]["mcbench"]["marks"], p["marks"]);
    EXPECT_EQ(p["spec"]["layer"][1]["name"], "primary");
    EXPECT_FALSE(p["spec"]["layer"][1].contains("data"));
    EXPECT_EQ(p["spec"]["data"]["values"].size(), p["marks"].get<std::size_t>());
  }
}

TEST(TraceRoutes, PlanarTracePlotsDrawThePathOverTheMapImage) {
  InProcessServer server;
  auto client = server.Client();
  const std::string id = testing::SubmitAndFinish(client, R"({"version": 1, "scenario": "lab-sim", "trials": 1, "seed": 2,
      "filter": {"type": "particle", "particles": 100}})");
  auto res = client.Get("/v1/jobs/" + id + "/trace/plots?point=0&trial=0");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  const json plots = json::parse(res->body)["plots"];
  ASSERT_EQ(plots.size(), 3U);
  const json& path = plots[2];
  EXPECT_EQ(path["kind"], "path");
  const json& image = path["spec"]["layer"][0];
  EXPECT_EQ(image["mark"]["type"], "image");
  const std::string url = image["data"]["values"][0]["url"];
  EXPECT_EQ(url.rfind("data:image/png;base64,", 0), 0U);
  EXPECT_EQ(path["spec"]["layer"].back()["data"]["values"].size(), 16U);  // the lab's beacons
  auto png = client.Get("/v1/maps/lab-map.png");
  ASSERT_TRUE(png);
  ASSERT_EQ(png->status, 200);
  EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(png->body.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(client.Get("/v1/maps/other.png")->status, 404);
  EXPECT_EQ(client.Get("/v1/maps/lab-map.pgm")->status, 404);
}

// A plugin's trace runs in a child process (`mcbench trace`) and carries the odometry too: the
// good test plugin's odom-echo returns the odometry pose it is given as its estimate, so its
// trace's estimate is the odom_* columns, to the digit.
TEST(TraceRoutes, APluginsTraceFromTheChildProcessCarriesTheOdometry) {
  ServeOptions o;
  o.plugin_dirs = {std::string(MCB_TEST_PLUGIN_DIR) + "/good"};
  InProcessServer server(o);
  auto client = server.Client();
  const std::string id = testing::SubmitAndFinish(client, R"({"version": 1, "scenario": "lab-sim", "trials": 1, "seed": 2,
      "filter": {"type": "odom-echo"}})");
  auto res = client.Get("/v1/jobs/" + id + "/trace?point=0&trial=0");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  const json doc = json::parse(res->body);
  const auto& cols = doc["columns"];
  const auto at = [&](const std::string& n) {
    return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), n) - cols.begin());
  };
  ASSERT_LT(at("odom_heading_rad"), cols.size());
  ASSERT_GT(doc["rows"].size(), 100U);
  for (const json& row : doc["rows"]) {
    ASSERT_FALSE(row[at("odom_x_m")].is_null());
    EXPECT_EQ(row[at("est_x_m")], row[at("odom_x_m")]);
    EXPECT_EQ(row[at("est_y_m")], row[at("odom_y_m")]);
    EXPECT_EQ(row[at("est_heading_rad")], row[at("odom_heading_rad")]);
  }
  auto plots = client.Get("/v1/jobs/" + id + "/trace/plots?point=0&trial=0");
  ASSERT_TRUE(plots);
  ASSERT_EQ(plots->status, 200) << plots->body;
  const json path = json::parse(plots->body)["plots"][2]["spec"];
  EXPECT_EQ(path["usermeta"]["mcbench"]["series"]["odometry"].get<std::size_t>(), doc["rows"].size());
}

TEST(TraceRoutes, APluginThatCrashesInATraceFailsTheRequestNotTheService) {
  ServeOptions o;
  o.plugin_dirs = {std::string(MCB_TEST_PLUGIN_DIR) + "/segv_at_step"};
  InProcessServer server(o);
  auto client = server.Client();
  const std::string id = testing::SubmitAndFinish(client, R"({"version": 1, "scenario": "lab-sim", "trials": 1, "seed": 2,
      "filter": {"type": "segv-at-step", "step": 3}})", "failed");
  auto res = client.Get("/v1/jobs/" + id + "/trace?point=0&trial=0");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 500);
  EXPECT_NE(res->body.find("SIGSEGV"), std::string::npos) << res->body;
  auto health = client.Get("/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
}

}  // namespace
}  // namespace mcb::serve
