// Issue 13 item 10, service parts: Retry-After when no running job has an ETA yet, and the
// Bearer scheme matched case-insensitively (RFC 7235 section 2.1).
#include <sys/stat.h>

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "server_test_support.h"

namespace mcb::serve {
namespace {

using nlohmann::json;
using testing::InProcessServer;

TEST(ApiFixes, RetryAfterIsShortWhenNoRunningJobHasAnEtaYet) {
  // A "worker" that never reports: its job runs with no ETA for as long as the test needs.
  testing::TempDir dir;
  const std::string script = (dir.path() / "silent-worker.sh").string();
  {
    std::ofstream out(script);
    out << "#!/bin/sh\nexec sleep 60\n";
  }
  chmod(script.c_str(), 0755);
  ServeOptions o;
  o.max_queue = 1;
  o.worker_executable = script;
  InProcessServer server(o);
  auto client = server.Client();
  const std::string spec = *testing::RunnableSpec(10, 1);
  const std::string running = testing::Submit(client, spec);
  testing::WaitForJob(client, running, [](const json& j) { return j["status"] == "running"; });
  testing::Submit(client, spec);  // queued: the queue is full
  auto full = testing::PostJob(client, spec);
  ASSERT_TRUE(full);
  ASSERT_EQ(full->status, 429) << full->body;
  EXPECT_TRUE(client.Get(("/v1/jobs/" + running).c_str()) &&
              json::parse(client.Get(("/v1/jobs/" + running).c_str())->body)["progress"]["eta_s"].is_null());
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
