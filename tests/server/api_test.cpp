// The HTTP API's contract over real HTTP against an in-process service (real SQLite file):
// error codes and bodies, authentication, routing, idempotency, pagination, scenarios, health
// and metrics. Tests needing a runnable job spec skip when no robot can run yet.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "server_test_support.h"

namespace mcb::serve {
namespace {

using nlohmann::json;
using testing::InProcessServer;
using testing::InvalidSpec;
using testing::PostJob;
using testing::RunnableSpec;

// Every error body is {"error": {"code", "message", "field"}}.
void ExpectErrorBody(const httplib::Result& res, int status, const std::string& code) {
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, status) << res->body;
  const json body = json::parse(res->body, nullptr, false);
  ASSERT_TRUE(body.is_object()) << res->body;
  ASSERT_TRUE(body.contains("error")) << res->body;
  EXPECT_EQ(body["error"]["code"], code) << res->body;
  EXPECT_TRUE(body["error"]["message"].is_string());
  EXPECT_TRUE(body["error"].contains("field"));
}

TEST(ServeApi, MalformedJsonIs400WithAnErrorBody) {
  InProcessServer server;
  auto client = server.Client();
  auto res = PostJob(client, "{\"version\": 1,");
  ExpectErrorBody(res, 400, "malformed_json");
  EXPECT_NE(json::parse(res->body)["error"]["message"].get<std::string>().find("line 1"),
            std::string::npos);
}

TEST(ServeApi, InvalidSpecIs422AndNamesTheField) {
  InProcessServer server;
  auto client = server.Client();
  auto res = PostJob(client, InvalidSpec());
  ExpectErrorBody(res, 422, "invalid_spec");
  EXPECT_EQ(json::parse(res->body)["error"]["field"], "/trials");
  auto unknown = PostJob(client, R"({"version": 1, "scenario": "x", "trails": 3})");
  ExpectErrorBody(unknown, 422, "invalid_spec");
  EXPECT_EQ(json::parse(unknown->body)["error"]["field"], "/trails");
  // Nothing was accepted.
  auto list = client.Get("/v1/jobs");
  EXPECT_TRUE(json::parse(list->body)["jobs"].empty());
}

TEST(ServeApi, TrialsOverTheServerLimitAre422) {
  ServeOptions options;
  options.limits.max_trials = 5;
  InProcessServer server(options);
  auto client = server.Client();
  auto res = PostJob(client, R"({"version": 1, "scenario": "x", "trials": 6})");
  ExpectErrorBody(res, 422, "invalid_spec");
  EXPECT_EQ(json::parse(res->body)["error"]["field"], "/trials");
}

TEST(ServeApi, BodyOverTheLimitIs413) {
  ServeOptions options;
  options.max_body_bytes = 4096;
  InProcessServer server(options);
  auto client = server.Client();
  const std::string big = "{\"name\": \"" + std::string(8192, 'x') + "\"}";
  ExpectErrorBody(PostJob(client, big), 413, "too_large");
  // The server is still fine afterwards.
  auto health = server.Client().Get("/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
}

TEST(ServeApi, ConfiguredTokenIsRequiredAsABearerHeader) {
  ServeOptions options;
  options.token = "s3cret";
  InProcessServer server(options);
  auto client = server.Client();
  auto missing = client.Get("/v1/jobs");
  ExpectErrorBody(missing, 401, "unauthorized");
  EXPECT_EQ(missing->get_header_value("WWW-Authenticate"), "Bearer");
  ExpectErrorBody(client.Get("/v1/jobs", {{"Authorization", "Bearer wrong"}}), 401, "unauthorized");
  ExpectErrorBody(PostJob(client, InvalidSpec(), {{"Authorization", "s3cret"}}), 401,
                  "unauthorized");
  auto ok = client.Get("/v1/jobs", {{"Authorization", "Bearer s3cret"}});
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
  // With the token the request reaches validation.
  ExpectErrorBody(PostJob(client, InvalidSpec(), {{"Authorization", "Bearer s3cret"}}), 422,
                  "invalid_spec");
  EXPECT_EQ(client.Get("/v1/health")->status, 200);
}

TEST(ServeApi, UnknownJobAndUnknownRouteAre404Json) {
  InProcessServer server;
  auto client = server.Client();
  ExpectErrorBody(client.Get("/v1/jobs/jnope"), 404, "not_found");
  ExpectErrorBody(client.Get("/v1/jobs/jnope/result"), 404, "not_found");
  ExpectErrorBody(client.Post("/v1/jobs/jnope/cancel", "", "application/json"), 404, "not_found");
  ExpectErrorBody(client.Get("/v2/anything"), 404, "not_found");
  ExpectErrorBody(client.Get("/no/such/page"), 404, "not_found");  // "/" is the dashboard
}

TEST(ServeApi, WrongMethodIs405WithAllow) {
  InProcessServer server;
  auto client = server.Client();
  auto res = client.Put("/v1/jobs", "{}", "application/json");
  ExpectErrorBody(res, 405, "method_not_allowed");
  EXPECT_EQ(res->get_header_value("Allow"), "POST, GET");
  ExpectErrorBody(client.Post("/v1/health", "", "application/json"), 405, "method_not_allowed");
  ExpectErrorBody(client.Delete("/v1/jobs/j1/result"), 405, "method_not_allowed");
}

// One raw HTTP/1.1 request over a TCP socket (no client library adding headers); returns the
// whole response as text.
std::string RawRequest(int port, const std::string& request) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  EXPECT_GE(fd, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string response;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
      ::send(fd, request.data(), request.size(), 0) == static_cast<ssize_t>(request.size())) {
    char buf[4096];
    for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) response.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return response;
}

TEST(ServeApi, BodylessRequestsAre405OnAWrongMethodAndOtherwiseNameTheMissingBody) {
  // cpp-httplib refuses a PATCH/PUT/POST without Content-Length before routing; the service
  // still answers 405 with Allow for a method the path does not have.
  // httplib waits for its read timeout (5 s) for a body that never comes: both requests at once.
  InProcessServer server;
  const int port = server.service().port();
  std::string post;
  std::thread post_thread([&] {
    post = RawRequest(port, "POST /v1/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  });
  const std::string patch =
      RawRequest(port, "PATCH /v1/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  post_thread.join();
  EXPECT_EQ(patch.rfind("HTTP/1.1 405", 0), 0u) << patch;
  EXPECT_NE(patch.find("Allow: POST, GET"), std::string::npos) << patch;
  EXPECT_NE(patch.find("\"method_not_allowed\""), std::string::npos) << patch;
  if (post.rfind("HTTP/1.1 400", 0) == 0) {  // httplib refused it: the message says why
    EXPECT_NE(post.find("needs a body with a Content-Length"), std::string::npos) << post;
  } else {  // it reached the handler as an empty body
    EXPECT_NE(post.find("\"malformed_json\""), std::string::npos) << post;
  }
  auto health = server.Client().Get("/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
}

TEST(ServeApi, BadListParametersAre400NamingTheParameter) {
  InProcessServer server;
  auto client = server.Client();
  auto status = client.Get("/v1/jobs?status=done");
  ExpectErrorBody(status, 400, "invalid_parameter");
  EXPECT_EQ(json::parse(status->body)["error"]["field"], "status");
  auto size = client.Get("/v1/jobs?page_size=0");
  ExpectErrorBody(size, 400, "invalid_parameter");
  EXPECT_EQ(json::parse(size->body)["error"]["field"], "page_size");
  ExpectErrorBody(client.Get("/v1/jobs?page_token=abc"), 400, "invalid_parameter");
}

TEST(ServeApi, HealthScenariosAndMetricsAnswer) {
  InProcessServer server;
  auto client = server.Client();
  auto health = client.Get("/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(json::parse(health->body)["status"], "ok");
  auto scenarios = client.Get("/v1/scenarios");
  ASSERT_TRUE(scenarios);
  EXPECT_EQ(scenarios->status, 200);
  EXPECT_TRUE(json::parse(scenarios->body)["scenarios"].is_array());
  client.Get("/v1/jobs/jnope");
  // A request is counted once its response is written, so the counts may trail the responses
  // (on a loaded machine by more than a moment): poll until both are in, for up to 10 s.
  const std::string counted_404 =
      "mcbench_http_requests_total{method=\"GET\",route=\"/v1/jobs/{id}\",status=\"404\"} 1";
  const std::string counted_health =
      "mcbench_http_request_duration_seconds_count{method=\"GET\",route=\"/v1/health\"} 1";
  std::string text;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < deadline &&
         (text.find(counted_404) == std::string::npos ||
          text.find(counted_health) == std::string::npos)) {
    auto metrics = client.Get("/metrics");
    ASSERT_TRUE(metrics);
    EXPECT_EQ(metrics->status, 200);
    EXPECT_EQ(metrics->get_header_value("Content-Type"), "text/plain; version=0.0.4");
    text = metrics->body;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_NE(text.find("mcbench_jobs{status=\"queued\"} 0"), std::string::npos) << text;
  EXPECT_NE(text.find("mcbench_queue_length 0"), std::string::npos);
  EXPECT_NE(text.find("mcbench_trials_per_second"), std::string::npos);
  EXPECT_NE(text.find(counted_404), std::string::npos) << text;
  EXPECT_NE(text.find(counted_health), std::string::npos) << text;
}

TEST(ServeApi, OddBodiesGetErrorBodiesAndTheServerStaysUp) {
  InProcessServer server;
  auto client = server.Client();
  ExpectErrorBody(PostJob(client, "{\"scenario\": " + std::string(100000, '[')), 422,
                  "invalid_spec");
  ExpectErrorBody(PostJob(client, "{\"version\": 1, \"name\": \"\xff\xfe\"}"), 400,
                  "malformed_json");
  ExpectErrorBody(PostJob(client, ""), 400, "malformed_json");
  ExpectErrorBody(PostJob(client, std::string("\0\x01\x02", 3)), 400, "malformed_json");
  for (const char* body : {"[1, 2]", "null", "42", "\"text\"", "{\"version\": \"1\"}"}) {
    auto res = PostJob(client, body);
    ASSERT_TRUE(res) << body;
    EXPECT_TRUE(res->status == 400 || res->status == 422) << body << " -> " << res->status;
    EXPECT_TRUE(json::parse(res->body).contains("error")) << res->body;
  }
  ExpectErrorBody(client.Get("/v1/jobs?page_size=99999999999999999999999"), 400,
                  "invalid_parameter");
  auto health = client.Get("/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
}

TEST(ServeApi, IdempotencyKeyReturnsTheSameJobAndRejectsAnotherSpec) {
  auto spec = RunnableSpec(2, 7);
  ASSERT_TRUE(spec) << "RunnableSpec: no bundled robot can run a job";
  InProcessServer server;
  auto client = server.Client();
  auto first = PostJob(client, *spec, {{"Idempotency-Key", "abc-1"}});
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, 202) << first->body;
  auto retry = PostJob(client, *spec, {{"Idempotency-Key", "abc-1"}});
  ASSERT_TRUE(retry);
  EXPECT_EQ(retry->status, 200);
  EXPECT_EQ(json::parse(retry->body)["id"], json::parse(first->body)["id"]);
  EXPECT_EQ(retry->get_header_value("Location"), first->get_header_value("Location"));
  auto other = PostJob(client, *RunnableSpec(3, 7), {{"Idempotency-Key", "abc-1"}});
  ExpectErrorBody(other, 422, "idempotency_conflict");
  auto fresh = PostJob(client, *spec, {{"Idempotency-Key", "abc-2"}});
  EXPECT_NE(json::parse(fresh->body)["id"], json::parse(first->body)["id"]);
  EXPECT_EQ(json::parse(client.Get("/v1/jobs")->body)["jobs"].size(), 2u);
}

TEST(ServeApi, ListPagesThroughEveryJobOnceNewestFirst) {
  auto spec = RunnableSpec(1, 3);
  ASSERT_TRUE(spec) << "RunnableSpec: no bundled robot can run a job";
  InProcessServer server;
  auto client = server.Client();
  std::vector<std::string> ids;
  for (int i = 0; i < 5; ++i) {
    auto res = PostJob(client, *spec);
    ASSERT_EQ(res->status, 202) << res->body;
    ids.push_back(json::parse(res->body)["id"]);
  }
  std::vector<std::string> listed;
  std::string token;
  int pages = 0;
  do {
    std::string path = "/v1/jobs?page_size=2";
    if (!token.empty()) path += "&page_token=" + token;
    auto res = client.Get(path.c_str());
    ASSERT_EQ(res->status, 200) << res->body;
    const json page = json::parse(res->body);
    for (const auto& j : page["jobs"]) listed.push_back(j["id"]);
    token = page["next_page_token"].is_null() ? "" : page["next_page_token"].get<std::string>();
    ++pages;
  } while (!token.empty() && pages < 10);
  EXPECT_EQ(pages, 3);
  const std::vector<std::string> newest_first(ids.rbegin(), ids.rend());
  EXPECT_EQ(listed, newest_first);
  for (const auto& id : ids)
    testing::WaitForJob(client, id, testing::IsFinishedJson);
  auto succeeded = client.Get("/v1/jobs?status=succeeded&page_size=100");
  EXPECT_EQ(json::parse(succeeded->body)["jobs"].size(), 5u);
  auto queued = client.Get("/v1/jobs?status=queued");
  EXPECT_TRUE(json::parse(queued->body)["jobs"].empty());
}

}  // namespace
}  // namespace mcb::serve
