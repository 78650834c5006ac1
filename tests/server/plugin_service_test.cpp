// Plugins through the service: GET /v1/filters lists them, a plugin job gives the result
// `mcbench run` gives, and deliberately bad plugins (tests/plugins/: a segfault at step k, an
// endless loop, a 10 GiB allocation, NaN covariance, an exception) fail their job or trials
// with a clear error while the service stays up and runs the next job.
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
using testing::PostJob;
using testing::Submit;
using testing::WaitForJob;

const std::string kExamples = MCB_EXAMPLE_PLUGIN_DIR;
const std::string kBad = MCB_TEST_PLUGIN_DIR;

ServeOptions WithPlugins() {
  ServeOptions o;
  o.plugin_dirs = {kExamples, kBad + "/segv_at_step", kBad + "/endless", kBad + "/huge_alloc",
                   kBad + "/nan_cov", kBad + "/throws"};
  return o;
}

std::string LabSpec(const std::string& filter, int trials) {
  return R"({"version": 1, "scenario": "lab-sim", "trials": )" + std::to_string(trials) +
         R"(, "seed": 2, "filter": )" + filter + "}";
}

// The service answers and a good plugin job succeeds after whatever happened before.
void ExpectTheServiceStillRunsJobs(httplib::Client& client) {
  auto health = client.Get("/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  const std::string id = Submit(client, LabSpec(R"({"type": "planar-ukf"})", 2));
  const json next = WaitForJob(client, id, IsFinishedJson);
  EXPECT_EQ(next["status"], "succeeded") << next.dump();
}

TEST(PluginService, FiltersEndpointListsBuiltInsAndPluginsWithTheirSchema) {
  InProcessServer server(WithPlugins());
  auto client = server.Client();
  auto res = client.Get("/v1/filters");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200);
  const json j = json::parse(res->body);
  bool ukf = false, particle = false;
  for (const auto& f : j["filters"]) {
    if (f["type"] == "planar-ukf") {
      ukf = true;
      EXPECT_NE(f["origin"].get<std::string>().find("planar_ukf.so"), std::string::npos);
      EXPECT_FALSE(f["parameters"].empty());
    }
    particle = particle || (f["type"] == "particle" && f["origin"] == "built-in");
  }
  EXPECT_TRUE(ukf) << res->body;
  EXPECT_TRUE(particle) << res->body;
}

TEST(PluginService, BothExamplesGiveTheResultTheCliGives) {
  InProcessServer server(WithPlugins());
  auto client = server.Client();
  for (const std::string& spec :
       {LabSpec(R"({"type": "planar-ukf"})", 4),
        std::string(R"({"version": 1, "scenario": "rail-sim", "trials": 4, "seed": 2,)"
                    R"( "filter": {"type": "rail-alpha-beta"}})")}) {
    const std::string id = Submit(client, spec);
    const json job = WaitForJob(client, id, IsFinishedJson);
    ASSERT_EQ(job["status"], "succeeded") << job.dump();
    auto res = client.Get("/v1/jobs/" + id + "/result");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200);

    testing::TempDir dir;
    std::ofstream(dir.path() / "spec.json") << spec;
    const auto cli = mcb::testing::RunMcbench("run " + (dir.path() / "spec.json").string() +
                                                  " --plugin-dir " + kExamples + " -o " +
                                                  (dir.path() / "r.json").string(),
                                              dir.path());
    ASSERT_EQ(cli.exit_code, 0) << cli.err;
    EXPECT_EQ(testing::WithoutTiming(res->body),
              testing::WithoutTiming(mcb::testing::Slurp(dir.path() / "r.json")))
        << spec;
  }
}

TEST(PluginService, APluginThatSegfaultsFailsItsJobNamingTheSignal) {
  InProcessServer server(WithPlugins());
  auto client = server.Client();
  const std::string id = Submit(client, LabSpec(R"({"type": "segv-at-step", "step": 5})", 3));
  const json job = WaitForJob(client, id, IsFinishedJson);
  ASSERT_EQ(job["status"], "failed") << job.dump();
  EXPECT_NE(job["error"].get<std::string>().find("SIGSEGV"), std::string::npos) << job.dump();
  ExpectTheServiceStillRunsJobs(client);
}

TEST(PluginService, APluginInAnEndlessLoopIsStoppedByTheJobTimeout) {
  ServeOptions o = WithPlugins();
  // Long enough for the good job after it (a lab-sim plan in a fresh worker) on a loaded
  // machine: at 3 s that job, too, was killed by the timeout.
  o.job_timeout_s = 10;
  InProcessServer server(o);
  auto client = server.Client();
  const std::string id = Submit(client, LabSpec(R"({"type": "endless"})", 1));
  const json job = WaitForJob(client, id, IsFinishedJson);
  ASSERT_EQ(job["status"], "failed") << job.dump();
  EXPECT_NE(job["error"].get<std::string>().find("job-timeout"), std::string::npos) << job.dump();
  ExpectTheServiceStillRunsJobs(client);
}

TEST(PluginService, APluginThatAllocatesTenGigabytesHitsTheMemoryLimit) {
  ServeOptions o = WithPlugins();
  o.job_memory_limit_bytes = 2ULL << 30;
  InProcessServer server(o);
  auto client = server.Client();
  const std::string id = Submit(client, LabSpec(R"({"type": "huge-alloc"})", 1));
  const json job = WaitForJob(client, id, IsFinishedJson);
  // Under the worker's address-space limit the 10 GiB malloc inside create() fails: the plugin
  // reports it, that trial fails with its message, and the job ends with the error counted.
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  auto res = client.Get("/v1/jobs/" + id + "/result");
  ASSERT_TRUE(res);
  const json doc = json::parse(res->body);
  EXPECT_EQ(doc["points"][0]["failures"]["errors"], 1) << res->body;
  EXPECT_NE(doc["points"][0]["errors"][0]["message"].get<std::string>().find("10 GiB"),
            std::string::npos)
      << res->body;
  ExpectTheServiceStillRunsJobs(client);
}

TEST(PluginService, NanCovarianceAndExceptionsFailTrialsNotTheJob) {
  InProcessServer server(WithPlugins());
  auto client = server.Client();
  for (const char* type : {"nan-cov", "throws"}) {
    const std::string id = Submit(client, LabSpec(std::string(R"({"type": ")") + type + "\"}", 2));
    const json job = WaitForJob(client, id, IsFinishedJson);
    ASSERT_EQ(job["status"], "succeeded") << job.dump();
    auto res = client.Get("/v1/jobs/" + id + "/result");
    ASSERT_TRUE(res);
    const json doc = json::parse(res->body);
    EXPECT_EQ(doc["points"][0]["failures"]["errors"], 2) << type << ": " << res->body;
  }
}

}  // namespace
}  // namespace mcb::serve
