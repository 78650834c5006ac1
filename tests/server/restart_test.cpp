// Crash safety with the real `mcbench serve` binary: SIGKILL in the middle of a job (its worker
// process dies with the service), restart on the same database, and the resumed job's result
// equals an uninterrupted run's outside timing/engine; SIGTERM checkpoints and exits 0. Needs a runnable robot (skips otherwise).
#include <signal.h>
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include "server_test_support.h"

namespace mcb::serve {
namespace {

using nlohmann::json;
using testing::IsFinishedJson;
using testing::PostJob;
using testing::ReadAll;
using testing::RunnableSpec;
using testing::ServerProcess;
using testing::TempDir;
using testing::WaitForJob;

// Trials for a job that runs about `seconds` on this machine with every core, so that a kill
// lands mid-job; sized from a pilot run (no timing is asserted).
std::int64_t TrialsLasting(double seconds) {
  const double per_trial = std::max(1e-5, testing::SecondsPerTrial());
  const double cores = std::max(1u, std::thread::hardware_concurrency());
  return std::clamp<std::int64_t>(static_cast<std::int64_t>(seconds * cores / per_trial), 40, 100'000);
}

// The largest "trials_reused" a log reports for a job start.
long MaxTrialsReused(const std::string& log) {
  long best = -1;
  const std::regex re("\"trials_reused\":([0-9]+)");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), re); it != std::sregex_iterator(); ++it)
    best = std::max(best, std::stol((*it)[1]));
  return best;
}

// True once `pid` has exited (gone, or a zombie nobody has reaped yet), within `timeout`.
bool ProcessEnds(pid_t pid, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!stat || !std::getline(stat, line)) return true;
    const auto paren = line.rfind(')');
    if (paren != std::string::npos && paren + 2 < line.size() && line[paren + 2] == 'Z') return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// Submits `spec` to `server` and waits until the job is running with at least `done` trials
// finished; the job id goes to *id. Fails the test if the job finishes first.
void SubmitAndWaitUntilRunning(ServerProcess& server, const std::string& spec, std::int64_t done,
                               std::string* id, pid_t* worker_pid = nullptr) {
  auto client = server.Client();
  auto res = PostJob(client, spec);
  ASSERT_EQ(res->status, 202) << res->body;
  *id = json::parse(res->body)["id"];
  const json job = WaitForJob(client, *id, [&](const json& j) {
    return IsFinishedJson(j) || j["progress"]["trials_done"].get<std::int64_t>() >= done;
  });
  ASSERT_EQ(job["status"], "running") << "job finished before the signal; wanted " << done
                                      << " trials done";
  ASSERT_TRUE(job["worker_pid"].is_number()) << job.dump();
  if (worker_pid != nullptr) *worker_pid = job["worker_pid"].get<pid_t>();
}

TEST(ServeRestart, SigkillMidJobThenRestartResumesToTheUninterruptedResult) {
  ASSERT_TRUE(RunnableSpec(1, 1)) << "RunnableSpec: no bundled robot can run a job";
  // 4 s of work: long enough that the job cannot finish in the 400 ms between reaching a third
  // of its trials and the kill even when the pilot run was measured on a busy machine.
  const std::int64_t trials = TrialsLasting(4.0);
  const std::string spec = *RunnableSpec(trials, 2024);
  TempDir dir;
  const std::string db = (dir.path() / "jobs.db").string();
  const std::string log = (dir.path() / "serve.log").string();
  std::string id;
  {
    ServerProcess first(db, log);
    ASSERT_GT(first.port(), 0) << ReadAll(log);
    // Kill once a good part of the trials is done, and some of them are surely committed
    // (the writer commits every 200 ms).
    pid_t worker = 0;
    SubmitAndWaitUntilRunning(first, spec, trials / 3, &id, &worker);
    if (HasFatalFailure()) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    first.Kill(SIGKILL);
    const int status = first.Wait(std::chrono::seconds(10));
    ASSERT_TRUE(WIFSIGNALED(status));
    EXPECT_TRUE(ProcessEnds(worker, std::chrono::seconds(10)))
        << "the job's worker outlived its service";
  }
  {
    ServerProcess second(db, log);
    ASSERT_GT(second.port(), 0) << ReadAll(log);
    auto client = second.Client();
    const json job = WaitForJob(client, id, IsFinishedJson, std::chrono::seconds(120));
    ASSERT_EQ(job["status"], "succeeded") << job.dump();
    EXPECT_EQ(job["progress"]["trials_done"], trials);
    auto result = client.Get(("/v1/jobs/" + id + "/result").c_str());
    ASSERT_EQ(result->status, 200);
    const long reused = MaxTrialsReused(ReadAll(log));
    EXPECT_GT(reused, 0) << "the restarted job ran every trial again";
    EXPECT_LT(reused, trials);
    EXPECT_EQ(testing::WithoutTiming(result->body),
              testing::WithoutTiming(testing::ReferenceResult(spec)));
  }
}

TEST(ServeRestart, SigtermCheckpointsTheRunningJobAndExitsZero) {
  ASSERT_TRUE(RunnableSpec(1, 1)) << "RunnableSpec: no bundled robot can run a job";
  const std::int64_t trials = TrialsLasting(1.5);
  const std::string spec = *RunnableSpec(trials, 77);
  TempDir dir;
  const std::string db = (dir.path() / "jobs.db").string();
  const std::string log = (dir.path() / "serve.log").string();
  std::string id;
  {
    ServerProcess first(db, log);
    ASSERT_GT(first.port(), 0) << ReadAll(log);
    SubmitAndWaitUntilRunning(first, spec, trials / 4, &id);
    if (HasFatalFailure()) return;
    first.Kill(SIGTERM);
    const int status = first.Wait(std::chrono::seconds(30));
    ASSERT_TRUE(WIFEXITED(status)) << status;
    EXPECT_EQ(WEXITSTATUS(status), 0);
  }
  ServerProcess second(db, log);
  auto client = second.Client();
  const json job = WaitForJob(client, id, IsFinishedJson, std::chrono::seconds(120));
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_GT(MaxTrialsReused(ReadAll(log)), 0);
  auto result = client.Get(("/v1/jobs/" + id + "/result").c_str());
  EXPECT_EQ(testing::WithoutTiming(result->body),
            testing::WithoutTiming(testing::ReferenceResult(spec)));
}

}  // namespace
}  // namespace mcb::serve
