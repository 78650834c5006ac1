#pragma once
// Shared helpers of the server tests: a job spec the current engine can run, an in-process
// service on a free port with a temporary SQLite file, the real `mcbench serve` binary as a
// child process, polling, and result comparison outside "timing"/"engine".
#include <httplib.h>
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "serve/service.h"
#include "support/result_compare.h"

namespace mcb::serve::testing {

// A fresh directory under the system temp dir, removed on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The first of a few candidate specs (simulated rail, recorded rail, planar...) that PlanJob
// accepts with the bundled data, with `trials` and `seed` filled in; nullopt when no robot
// can run yet (tests that need one skip).
std::optional<std::string> RunnableSpec(std::int64_t trials, std::uint64_t seed);
// A spec that is valid JSON but fails validation at /trials.
std::string InvalidSpec();

// The result document RunJob gives for `spec` in this process (threads: every core).
std::string ReferenceResult(const std::string& spec);
// TrialsToCsv of that run without its last column (wall_s, a timing).
std::string ReferenceCsvWithoutWallTime(const std::string& spec);
std::string WithoutLastColumn(const std::string& csv);
// Seconds one trial of RunnableSpec takes here, measured on a small pilot run.
double SecondsPerTrial();
using mcb::testing::WithoutTiming;  // support/result_compare.h

// An in-process Service on 127.0.0.1, any free port, a temp database; its jobs run in worker
// processes of the built `mcbench` binary.
class InProcessServer {
 public:
  explicit InProcessServer(ServeOptions options = {});
  ~InProcessServer();
  httplib::Client Client() const;
  const std::string& db_path() const { return db_path_; }
  Service& service() { return *service_; }
  ServeOptions& options() { return options_; }

 private:
  TempDir dir_;
  ServeOptions options_;
  std::string db_path_;
  std::unique_ptr<Service> service_;
};

// `mcbench serve` as a child process (fork/exec of the built binary).
class ServerProcess {
 public:
  ServerProcess(const std::string& db_path, const std::string& stderr_path,
                std::vector<std::string> extra_args = {});
  ~ServerProcess();  // SIGKILL if still running
  int port() const { return port_; }
  httplib::Client Client() const;
  void Kill(int signal);
  // Waits for exit; returns the exit status (as waitpid gives it), or -1 on timeout.
  int Wait(std::chrono::seconds timeout);

 private:
  pid_t pid_ = -1;
  int port_ = 0;
};

// Polls GET /v1/jobs/{id} until `done(job)` holds or the timeout passes; returns the last job.
nlohmann::json WaitForJob(httplib::Client& client, const std::string& id,
                          const std::function<bool(const nlohmann::json&)>& done,
                          std::chrono::seconds timeout = std::chrono::seconds(60));
bool IsFinishedJson(const nlohmann::json& job);

// POST /v1/jobs expecting 202; returns the job id ("" and a test failure otherwise).
std::string Submit(httplib::Client& client, const std::string& spec);
// Submit, then wait (up to 120 s) for the job to finish with `status` (a test failure
// otherwise); returns its id.
std::string SubmitAndFinish(httplib::Client& client, const std::string& spec,
                            const std::string& status = "succeeded");
// Trials enough to keep a job running far longer than any test waits (it is cancelled, killed
// or timed out).
inline constexpr std::int64_t kLongTrials = 100'000;

// The whole file at `path` ("" when it cannot be read: a log not written yet).
std::string ReadAll(const std::string& path);
// The value of the Prometheus sample `name` (no labels) in /metrics text; -1 when absent.
double MetricValue(const std::string& metrics_text, const std::string& name);
// POST /v1/jobs; returns the response (status, headers, body).
httplib::Result PostJob(httplib::Client& client, const std::string& spec,
                        const httplib::Headers& headers = {});

}  // namespace mcb::serve::testing
