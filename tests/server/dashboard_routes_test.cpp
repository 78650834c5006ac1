// The dashboard's page, static files and read-only API (docs/dashboard-contract.md) over real
// HTTP against an in-process service with a real SQLite file and real worker processes.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "mcb/report/result_plots.h"
#include "mcb/runner/scenario_catalog.h"
#include "server_test_support.h"

namespace mcb::serve {
namespace {

using nlohmann::json;
using testing::InProcessServer;
using testing::IsFinishedJson;
using testing::Submit;
using testing::TempDir;
using testing::WaitForJob;

void Write(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

std::string GridSpec(const std::string& extra_filter = "") {
  return R"({"version": 1, "name": "dash", "scenario": "rail-sim", "trials": 3, "seed": 4,
      "filter": {"type": "ekf")" + extra_filter + R"(},
      "sweep": {"method": "grid", "parameters": {"filter.sigma_scale": {"values": [0.5, 2]},
                                                 "filter.fusion": {"values": ["sequential", "blue"]}}}})";
}

class WebDir {
 public:
  WebDir() {
    Write(dir_.path() / "index.html", "<!DOCTYPE html><title>mcbench</title>");
    Write(dir_.path() / "app.js", "console.log('app');");
    Write(dir_.path() / "style.css", "body{}");
    Write(dir_.path() / "vendor" / "vega.min.js", "var vega;");
    // Beside the web dir, where "/static/../NAME" would point.
    Write(dir_.path().parent_path() / "mcb-web-secret.txt", "TOP-SECRET-CONTENT");
  }
  ~WebDir() { std::filesystem::remove(dir_.path().parent_path() / "mcb-web-secret.txt"); }
  std::string path() const { return dir_.path().string(); }

 private:
  TempDir dir_;
};

TEST(DashboardRoutes, EveryViewAddressServesThePageAndStaticFilesTheirTypes) {
  WebDir web;
  ServeOptions o;
  o.web_dir = web.path();
  o.token = "sesame";
  InProcessServer server(o);
  auto client = server.Client();
  for (const char* view : {"/", "/submit", "/jobs/abc", "/jobs/abc/points/1/trials/2", "/compare?baseline=a&current=b"}) {
    auto res = client.Get(view);  // no token: the page holds no data
    ASSERT_TRUE(res) << view;
    EXPECT_EQ(res->status, 200) << view;
    EXPECT_EQ(res->body, "<!DOCTYPE html><title>mcbench</title>") << view;
    EXPECT_EQ(res->get_header_value("Content-Type"), "text/html; charset=utf-8") << view;
  }
  auto js = client.Get("/static/app.js");
  ASSERT_TRUE(js);
  EXPECT_EQ(js->status, 200);
  EXPECT_EQ(js->body, "console.log('app');");
  EXPECT_EQ(js->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  EXPECT_EQ(js->get_header_value("Cache-Control"), "no-cache");
  EXPECT_EQ(client.Get("/static/style.css")->get_header_value("Content-Type"), "text/css; charset=utf-8");
  auto vega = client.Get("/static/vendor/vega.min.js");
  ASSERT_TRUE(vega);
  EXPECT_EQ(vega->status, 200);
  EXPECT_EQ(vega->get_header_value("Cache-Control"), "public, max-age=86400");
  // Nothing outside the web dir, no hidden files, nothing missing.
  for (const char* bad : {"/static/..", "/static/../mcb-web-secret.txt", "/static/%2e%2e%2fmcb-web-secret.txt",
                          "/static/..%2fmcb-web-secret.txt", "/static/.hidden",
                          "/static/missing.js", "/static/vendor/../app.js", "/static/vendor/..%2fapp.js"}) {
    auto res = client.Get(bad);
    ASSERT_TRUE(res) << bad;
    EXPECT_EQ(res->status, 404) << bad;
    EXPECT_EQ(res->body.find("TOP-SECRET-CONTENT"), std::string::npos) << bad;
  }
  // The API still needs the token.
  EXPECT_EQ(client.Get("/v1/examples")->status, 401);
  EXPECT_EQ(client.Get("/v1/jobs/x/plots")->status, 401);
  EXPECT_EQ(client.Get("/v1/compare?baseline=a&current=b")->status, 401);
  EXPECT_EQ(client.Get("/v1/jobs/x/trace?point=0&trial=0")->status, 401);
  EXPECT_EQ(client.Get("/v1/examples", {{"Authorization", "Bearer sesame"}})->status, 200);
}

TEST(DashboardRoutes, AMissingWebDirIsA404PageNamingThePathAndTheBuild) {
  ServeOptions o;
  o.web_dir = "/nonexistent/mcbench-web";
  InProcessServer server(o);
  auto client = server.Client();
  auto res = client.Get("/");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 404);
  EXPECT_EQ(res->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(res->body.find("/nonexistent/mcbench-web/index.html"), std::string::npos);
  EXPECT_NE(res->body.find("--target mcbench"), std::string::npos);
  EXPECT_EQ(client.Get("/v1/health")->status, 200);
}

TEST(DashboardRoutes, ExamplesAreTheBundledJobSpecs) {
  InProcessServer server;
  auto client = server.Client();
  auto res = client.Get("/v1/examples");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200);
  const json list = json::parse(res->body);
  ASSERT_TRUE(list.is_array());
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(ScenarioCatalog::DefaultDir() / "jobs"))
    files += e.path().extension() == ".json";
  EXPECT_EQ(list.size(), files);
  bool demo = false;
  for (const auto& e : list) {
    if (e["name"] != "demo") continue;
    demo = true;
    EXPECT_EQ(e["file"], "demo.json");
    std::ifstream in(ScenarioCatalog::DefaultDir() / "jobs" / "demo.json");
    EXPECT_EQ(e["spec"], json::parse(in));
  }
  EXPECT_TRUE(demo);
}

TEST(DashboardRoutes, PlotsOfAFinishedSweepAreTheReportBuildersSpecsOfItsResult) {
  InProcessServer server;
  auto client = server.Client();
  const std::string id = testing::SubmitAndFinish(client, GridSpec());
  auto list = client.Get("/v1/jobs/" + id + "/plots");
  ASSERT_TRUE(list);
  ASSERT_EQ(list->status, 200) << list->body;
  const json plots = json::parse(list->body)["plots"];
  const std::string result = client.Get("/v1/jobs/" + id + "/result")->body;
  auto expected = report::ResultPlots(result, "result");
  ASSERT_TRUE(expected.ok());
  ASSERT_EQ(plots.size(), expected->size());
  std::set<std::string> kinds;
  for (std::size_t i = 0; i < plots.size(); ++i) {
    const json& p = plots[i];
    kinds.insert(p["kind"].get<std::string>());
    EXPECT_EQ(p["href"], "/v1/jobs/" + id + "/plots/" + p["name"].get<std::string>());
    auto one = client.Get(p["href"].get<std::string>());
    ASSERT_TRUE(one);
    ASSERT_EQ(one->status, 200);
    EXPECT_EQ(one->get_header_value("Content-Type"), "application/json");
    EXPECT_EQ(one->body, (*expected)[i].spec_json);
    const json spec = json::parse(one->body);
    EXPECT_EQ(spec["usermeta"]["mcbench"]["marks"], p["marks"]);
    EXPECT_EQ(spec["$schema"], "https://vega.github.io/schema/vega-lite/v5.json");
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"band", "errorbar", "heatmap", "forest", "distribution", "timing"}));
  auto missing = client.Get("/v1/jobs/" + id + "/plots/no-such-plot");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_NE(missing->body.find("no-such-plot"), std::string::npos);
  EXPECT_EQ(client.Get("/v1/jobs/nope/plots")->status, 404);
}

TEST(DashboardRoutes, PlotsAndComparisonOfAnUnfinishedJobAre409) {
  InProcessServer server;
  auto client = server.Client();
  // One worker: the second job waits in the queue behind the first.
  const std::string slow = R"({"version": 1, "scenario": "rail-sim", "trials": 100000, "seed": 1,
                               "filter": {"type": "ekf"}})";
  const std::string running = Submit(client, slow);
  const std::string queued = Submit(client, slow);
  auto res = client.Get("/v1/jobs/" + queued + "/plots");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 409);
  EXPECT_EQ(json::parse(res->body)["error"]["code"], "not_finished");
  EXPECT_EQ(client.Get("/v1/jobs/" + queued + "/plots/timing-trials_per_s")->status, 409);
  EXPECT_EQ(client.Get("/v1/compare?baseline=" + running + "&current=" + queued)->status, 409);
  client.Post("/v1/jobs/" + queued + "/cancel");
  client.Post("/v1/jobs/" + running + "/cancel");
}

TEST(DashboardRoutes, CompareGivesTheGateVerdictsAndAPairedPlot) {
  InProcessServer server;
  auto client = server.Client();
  const std::string baseline = testing::SubmitAndFinish(client, GridSpec());
  const std::string current = testing::SubmitAndFinish(client, GridSpec(R"(, "gate_probability": 0.9)"));
  auto res = client.Get("/v1/compare?baseline=" + baseline + "&current=" + current);
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  const json doc = json::parse(res->body);
  EXPECT_TRUE(doc["verdict"] == "pass" || doc["verdict"] == "regression");
  EXPECT_TRUE(doc["paired"].get<bool>());
  EXPECT_EQ(doc["baseline"], baseline);
  ASSERT_FALSE(doc["rows"].empty());
  std::size_t accuracy = 0;
  for (const auto& r : doc["rows"])
    if (r["kind"] == "accuracy" && r["baseline"].is_number() && r["current"].is_number() &&
        r["baseline"].get<double>() != 0)
      ++accuracy;
  ASSERT_EQ(doc["plots"].size(), 1U);
  EXPECT_EQ(doc["plots"][0]["kind"], "paired");
  EXPECT_EQ(doc["plots"][0]["marks"].get<std::size_t>(), accuracy);
  EXPECT_EQ(doc["plots"][0]["spec"]["usermeta"]["mcbench"]["marks"], doc["plots"][0]["marks"]);
  // The same job against itself passes with identical values.
  const json same = json::parse(client.Get("/v1/compare?baseline=" + baseline + "&current=" + baseline)->body);
  EXPECT_EQ(same["verdict"], "pass");
  auto missing = client.Get("/v1/compare?baseline=" + baseline);
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 400);
  EXPECT_EQ(json::parse(missing->body)["error"]["field"], "current");
  EXPECT_EQ(client.Get("/v1/compare?baseline=nope&current=" + current)->status, 404);
}

}  // namespace
}  // namespace mcb::serve
