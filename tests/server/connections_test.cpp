// Issue 13 item 1 and "Connections": slow and idle clients cannot stop the API, a whole request
// has a deadline, the limits close idle connections first, health and metrics answer when
// every slot is taken, a burst fits the backlog, a port in use is an error and a second
// service on one database is refused. Real sockets on 127.0.0.1 against the in-process service;
// every wait is bounded.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <chrono>
#include <thread>
#include <vector>

#include "server_test_support.h"

namespace mcb::serve {
namespace {

using nlohmann::json;
using testing::InProcessServer;
using testing::MetricValue;

// A raw TCP connection to the service; closed on destruction.
class RawConnection {
 public:
  explicit RawConnection(int port) {
    fd_ = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~RawConnection() {
    if (fd_ >= 0) close(fd_);
  }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;
  bool connected() const { return connected_; }
  bool Send(const std::string& text) {
    return send(fd_, text.data(), text.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(text.size());
  }
  // Everything the server sends until it closes or `timeout` passes.
  std::string ReadUntilClosed(std::chrono::milliseconds timeout) {
    std::string out;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 50) <= 0) continue;
      char buf[4096];
      const ssize_t n = recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) {
        closed_ = true;
        break;
      }
      out.append(buf, static_cast<std::size_t>(n));
    }
    return out;
  }
  bool closed() const { return closed_; }
  // One response: headers, then Content-Length bytes of body (or until closed / `timeout`).
  std::string ReadResponse(std::chrono::milliseconds timeout) {
    std::string out;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      const auto end = out.find("\r\n\r\n");
      if (end != std::string::npos) {
        const auto cl = out.find("Content-Length: ");
        const std::size_t length = cl == std::string::npos ? 0 : std::stoul(out.substr(cl + 16));
        if (out.size() >= end + 4 + length) break;
      }
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 50) <= 0) continue;
      char buf[4096];
      const ssize_t n = recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) break;
      out.append(buf, static_cast<std::size_t>(n));
    }
    return out;
  }

 private:
  int fd_ = -1;
  bool connected_ = false, closed_ = false;
};

// Connections that each began a request and then send one byte every 200 ms, until stopped
// (the reproduction of issue 13 item 1, faster).
class SlowClients {
 public:
  SlowClients(int port, int count) {
    for (int i = 0; i < count; ++i) {
      conns_.push_back(std::make_unique<RawConnection>(port));
      conns_.back()->Send("GET /v1/health HTTP/1.1\r\nHost: x\r\n");
    }
    thread_ = std::thread([this] {
      while (!stop_) {
        for (auto& c : conns_) c->Send("X");
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    });
  }
  ~SlowClients() {
    stop_ = true;
    thread_.join();
  }

 private:
  std::vector<std::unique_ptr<RawConnection>> conns_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

httplib::Client QuickClient(int port) {
  httplib::Client c("127.0.0.1", port);
  c.set_connection_timeout(5, 0);
  c.set_read_timeout(5, 0);
  return c;
}

TEST(Connections, EightSlowClientsDoNotStopHealthOrTheApi) {
  ServeOptions o;
  o.request_timeout_ms = 30'000;  // longer than the test: the slow clients stay in
  InProcessServer server(o);
  SlowClients slow(server.service().port(), 12);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  auto client = QuickClient(server.service().port());
  auto health = client.Get("/v1/health");
  ASSERT_TRUE(health) << "health did not answer with 12 slow clients connected: "
                      << httplib::to_string(health.error());
  EXPECT_EQ(health->status, 200);
  auto jobs = client.Get("/v1/jobs");
  ASSERT_TRUE(jobs);
  EXPECT_EQ(jobs->status, 200);
}

TEST(Connections, ARequestThatDoesNotArriveInTimeGets408AndIsClosed) {
  ServeOptions o;
  o.request_timeout_ms = 1'000;
  InProcessServer server(o);
  RawConnection c(server.service().port());
  ASSERT_TRUE(c.connected());
  ASSERT_TRUE(c.Send("POST /v1/jobs HTTP/1.1\r\nHost: x\r\n"));
  std::atomic<bool> stop{false};
  std::thread dribble([&] {  // one header byte every 100 ms: each recv is quick, the whole is not
    while (!stop && c.Send("X")) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  });
  const std::string answer = c.ReadUntilClosed(std::chrono::seconds(10));
  stop = true;
  dribble.join();
  EXPECT_EQ(answer.rfind("HTTP/1.1 408", 0), 0u) << answer;
  EXPECT_NE(answer.find("request_timeout"), std::string::npos) << answer;
  EXPECT_TRUE(c.closed());
  // A slow body is bounded the same way.
  RawConnection b(server.service().port());
  ASSERT_TRUE(b.Send("POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Length: 100\r\n\r\n{\"ver"));
  const std::string body_answer = b.ReadUntilClosed(std::chrono::seconds(10));
  EXPECT_EQ(body_answer.rfind("HTTP/1.1 408", 0), 0u) << body_answer;
  auto metrics = QuickClient(server.service().port()).Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_GE(MetricValue(metrics->body, "mcbench_http_request_timeouts_total"), 2.0) << metrics->body;
}

TEST(Connections, TwoHundredIdleSocketsDoNotDelayHealth) {
  ServeOptions o;
  o.max_connections_per_client = 32;
  o.keep_alive_timeout_ms = 60'000;  // the idle sockets are not timed out: they are evicted
  InProcessServer server(o);
  std::vector<std::unique_ptr<RawConnection>> idle;
  for (int i = 0; i < 200; ++i) {
    idle.push_back(std::make_unique<RawConnection>(server.service().port()));
    ASSERT_TRUE(idle.back()->connected()) << "connection " << i;
  }
  auto client = QuickClient(server.service().port());
  auto health = client.Get("/v1/health");
  ASSERT_TRUE(health) << httplib::to_string(health.error());
  EXPECT_EQ(health->status, 200);
  auto metrics = client.Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_GE(MetricValue(metrics->body, "mcbench_http_connections_evicted_total"), 168.0)
      << metrics->body;
  // An evicted connection is counted until its handler has closed it, which on a loaded
  // machine may be after this request: the count must come down to the cap, not be there yet.
  for (int i = 0; i < 100 && MetricValue(metrics->body, "mcbench_http_connections") > 40.0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    metrics = client.Get("/metrics");
    ASSERT_TRUE(metrics);
  }
  EXPECT_LE(MetricValue(metrics->body, "mcbench_http_connections"), 40.0) << metrics->body;
}

TEST(Connections, WithEverySlotBusyHealthAndMetricsStillAnswerAndTheApiSays503) {
  ServeOptions o;
  o.max_connections_per_client = 4;
  o.request_timeout_ms = 30'000;
  InProcessServer server(o);
  SlowClients slow(server.service().port(), 4);  // busy, not idle: nothing to evict
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  auto client = QuickClient(server.service().port());
  auto health = client.Get("/v1/health");
  ASSERT_TRUE(health) << httplib::to_string(health.error());
  EXPECT_EQ(health->status, 200);
  auto metrics = client.Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_EQ(metrics->status, 200);
  EXPECT_GE(MetricValue(metrics->body, "mcbench_http_connections_overflow_total"), 1.0);
  auto jobs = client.Get("/v1/jobs");
  ASSERT_TRUE(jobs);
  EXPECT_EQ(jobs->status, 503);
  EXPECT_EQ(json::parse(jobs->body)["error"]["code"], "too_many_connections");
  EXPECT_EQ(jobs->get_header_value("Retry-After"), "1");
  // A client cannot claim the overflow mark for itself on a normal connection either way.
}

TEST(Connections, ABurstOfConnectionsIsAnsweredWithoutResets) {
  ServeOptions o;
  o.max_connections = 400;
  o.max_connections_per_client = 400;
  InProcessServer server(o);
  const int port = server.service().port();
  constexpr int kClients = 300;
  std::vector<std::unique_ptr<RawConnection>> burst;
  for (int i = 0; i < kClients; ++i) {  // faster than the accept loop: the backlog holds them
    burst.push_back(std::make_unique<RawConnection>(port));
    ASSERT_TRUE(burst.back()->connected()) << "connection " << i;
    burst.back()->Send("GET /v1/health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  }
  int answered = 0;
  for (auto& c : burst) {
    const std::string a = c->ReadUntilClosed(std::chrono::seconds(10));
    if (a.rfind("HTTP/1.1 200", 0) == 0) ++answered;
  }
  EXPECT_EQ(answered, kClients);
}

// Resident set size of this process (the in-process service and the test), kB.
long RssKb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

// Issue 13 item 10: RSS grew from 150 to 281 MB over 24,000 requests. One unbounded growth
// found: the request metrics were keyed by whatever method a refused request carried (each
// fuzzed method made a new label set); methods are now a fixed set ("other" for the rest).
// After a warm-up, more requests of every kind must not grow the metrics or, much, the RSS.
TEST(Connections, ManyRequestsWithOddMethodsKeepMetricsAndMemoryBounded) {
  InProcessServer server;
  const int port = server.service().port();
  auto client = QuickClient(port);
  auto send_batch = [&](int from, int count) {
    for (int i = from; i < from + count; ++i) {
      RawConnection c(port);
      c.Send("M" + std::to_string(i) + "X /v1/health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
      EXPECT_EQ(c.ReadResponse(std::chrono::seconds(5)).rfind("HTTP/1.1 400", 0), 0u);
      if (i % 4 == 0) {  // and requests the service parses: health, bad specs, bad JSON
        client.Get("/v1/health");
        testing::PostJob(client, testing::InvalidSpec());
        testing::PostJob(client, "{\"version\": 1, \"trials\": " + std::to_string(i));
      }
    }
  };
  send_batch(0, 1500);  // warm-up: thread stacks, allocator arenas, label sets
  const std::size_t metrics_before = client.Get("/metrics")->body.size();
  const long rss_before = RssKb();
  send_batch(1500, 4500);
  const std::size_t metrics_after = client.Get("/metrics")->body.size();
  const long rss_after = RssKb();
  EXPECT_LT(metrics_after, metrics_before + 2048) << "the metrics grew with each new method";
  ASSERT_GT(rss_before, 0);
  EXPECT_LT(static_cast<double>(rss_after) / static_cast<double>(rss_before), 1.2)
      << rss_before << " kB -> " << rss_after << " kB over 4,500 more requests";
}

TEST(Connections, APortInUseIsAnErrorNotASharedListener) {
  InProcessServer first;
  ServeOptions o;
  o.port = first.service().port();
  o.db_path = first.db_path() + "-second";
  std::string error;
  auto second = Service::Create(o, *DataRoot::Find(""), *ScenarioCatalog::Load(ScenarioCatalog::DefaultDir()),
                                nullptr, &error);
  ASSERT_NE(second, nullptr) << error;
  EXPECT_EQ(second->Bind(&error), 0);
  EXPECT_NE(error.find("in use"), std::string::npos) << error;
}

TEST(Connections, ASecondServiceOnTheSameDatabaseIsRefused) {
  InProcessServer first;
  ServeOptions o;
  o.port = 0;
  o.db_path = first.db_path();
  std::string error;
  auto second = Service::Create(o, *DataRoot::Find(""), *ScenarioCatalog::Load(ScenarioCatalog::DefaultDir()),
                                nullptr, &error);
  EXPECT_EQ(second, nullptr);
  EXPECT_NE(error.find("in use by another mcbench serve"), std::string::npos) << error;
}

}  // namespace
}  // namespace mcb::serve
