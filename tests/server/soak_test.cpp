// The soak: the real `mcbench serve` is killed with SIGKILL at random moments while sweeps run
// (at least 10 cycles), restarted on the same database each time, and every job it accepted
// must finish with the result an uninterrupted run gives (outside timing/engine). Bounded: a
// dozen cycles of well under a second of work each, then the last start runs what is left.
#include <signal.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "server_test_support.h"

namespace mcb::serve {
namespace {

using nlohmann::json;
using testing::ReadAll;
using testing::ServerProcess;

// A two-point list sweep over the runnable spec's filter, sized to run about `seconds`.
std::string SweepSpec(double seconds, std::uint64_t seed) {
  const double per_trial = std::max(1e-5, testing::SecondsPerTrial());
  const double cores = std::max(1u, std::thread::hardware_concurrency());
  const auto trials = std::clamp<std::int64_t>(
      static_cast<std::int64_t>(seconds * cores / per_trial / 2.0), 20, 50'000);
  json spec = json::parse(*testing::RunnableSpec(trials, seed));
  json narrow = spec["filter"];
  if (narrow.contains("particles")) narrow["particles"] = 100;
  else if (narrow.contains("sensors")) narrow["sensors"] = {"sonar1"};
  spec["sweep"] = {{"method", "list"},
                   {"points", json::array({json{{"filter", spec["filter"]}}, json{{"filter", narrow}}})}};
  return spec.dump();
}

TEST(Soak, RandomKillsDuringSweepsLoseNoAcceptedJobAndChangeNoResult) {
  testing::TempDir dir;
  const std::string db = (dir.path() / "soak.db").string();
  const std::string log = (dir.path() / "serve.log").string();
  std::vector<std::string> specs;
  for (std::uint64_t seed : {41u, 42u, 43u}) specs.push_back(SweepSpec(0.4, seed));
  std::vector<std::string> references;
  for (const std::string& spec : specs) {
    references.push_back(testing::WithoutTiming(testing::ReferenceResult(spec)));
    ASSERT_EQ(references.back().rfind("plan failed", 0), std::string::npos) << references.back();
  }

  const unsigned seed = std::random_device{}();
  std::printf("[soak] kill-delay seed %u\n", seed);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> delay_ms(100, 500);
  std::map<std::string, std::size_t> accepted;  // job id -> spec index
  constexpr int kCycles = 12;
  for (int cycle = 0; cycle < kCycles; ++cycle) {
    ServerProcess server(db, log);
    ASSERT_GT(server.port(), 0) << "cycle " << cycle << ": the service did not start\n" << ReadAll(log);
    auto client = server.Client();
    if (cycle < 9) {  // a new job in most cycles, so kills land in queued and running ones
      const std::size_t which = static_cast<std::size_t>(cycle) % specs.size();
      auto res = testing::PostJob(client, specs[which]);
      ASSERT_TRUE(res) << "cycle " << cycle;
      ASSERT_EQ(res->status, 202) << res->body;
      accepted[json::parse(res->body)["id"]] = which;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    server.Kill(SIGKILL);
    ASSERT_NE(server.Wait(std::chrono::seconds(10)), -1) << "cycle " << cycle;
  }

  ServerProcess last(db, log);
  ASSERT_GT(last.port(), 0) << ReadAll(log);
  auto client = last.Client();
  for (const auto& [id, which] : accepted) {
    const json job = testing::WaitForJob(client, id, testing::IsFinishedJson, std::chrono::seconds(90));
    ASSERT_EQ(job.value("status", ""), "succeeded") << id << ": " << job.dump();
    auto result = client.Get(("/v1/jobs/" + id + "/result").c_str());
    ASSERT_TRUE(result);
    EXPECT_EQ(testing::WithoutTiming(result->body), references[which]) << "job " << id;
  }
  EXPECT_EQ(accepted.size(), 9u);
}

}  // namespace
}  // namespace mcb::serve
