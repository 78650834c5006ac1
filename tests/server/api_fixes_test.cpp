// Issue 13 item 10, service parts: Retry-After when no running job has an ETA yet, and the
// Bearer scheme matched case-insensitively (RFC 7235 section 2.1).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "server_test_support.h"

namespace mcb::serve {
namespace {

using nlohmann::json;
using testing::InProcessServer;

TEST(ApiFixes, RetryAfterIsShortWhenNoRunningJobHasAnEtaYet) {
  // A real job through the real worker: the slow_step plugin (tests/plugins/) sleeps 0.2 s in
  // each step, so its one trial (hundreds of steps) has not finished, and the job has no ETA,
  // for as long as the test needs; it uses no CPU meanwhile.
  ServeOptions o;
  o.max_queue = 1;
  o.plugin_dirs = {std::string(MCB_TEST_PLUGIN_DIR) + "/slow_step"};
  InProcessServer server(o);
  auto client = server.Client();
  const std::string spec =
      R"({"version": 1, "scenario": "lab-sim", "trials": 1, "seed": 3,)"
      R"( "filter": {"type": "slow-step", "step_s": 0.2}})";
  const std::string running = testing::Submit(client, spec);
  // Running in a real worker process (its pid is known once the worker has started).
  testing::WaitForJob(client, running, [](const json& j) {
    return j["status"] == "running" && j["worker_pid"].is_number();
  });
  testing::Submit(client, spec);  // queued: the queue is full
  auto full = testing::PostJob(client, spec);
  ASSERT_TRUE(full);
  ASSERT_EQ(full->status, 429) << full->body;
  auto status = client.Get(("/v1/jobs/" + running).c_str());
  ASSERT_TRUE(status);
  const json now = json::parse(status->body);
  ASSERT_EQ(now["status"], "running") << now.dump();
  EXPECT_EQ(now["progress"]["trials_done"], 0) << now.dump();
  EXPECT_TRUE(now["progress"]["eta_s"].is_null()) << now.dump();
  EXPECT_EQ(full->get_header_value("Retry-After"), "1") << "no ETA and no finished run: 1 s, not 60";
}

TEST(ApiFixes, TheBearerSchemeIsCaseInsensitive) {
  ServeOptions o;
  o.token = "s3cret";
  InProcessServer server(o);
  auto client = server.Client();
  for (const char* header : {"Bearer s3cret", "bearer s3cret", "BEARER s3cret", "bEaReR   s3cret"}) {
    auto res = client.Get("/v1/jobs", {{"Authorization", header}});
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 200) << header;
  }
  for (const char* header : {"Bearers3cret", "Basic s3cret", "bearer wrong", "bearer ", "bearer"}) {
    auto res = client.Get("/v1/jobs", {{"Authorization", header}});
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 401) << header;
  }
}

}  // namespace
}  // namespace mcb::serve
