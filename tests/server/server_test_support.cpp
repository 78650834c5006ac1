#include "server_test_support.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <random>
#include <thread>

#include "mcb/core/data_root.h"
#include "mcb/core/file_read.h"
#include "mcb/plugin/plugin_library.h"
#include "mcb/runner/job_spec.h"
#include "mcb/runner/monte_carlo.h"
#include "mcb/runner/result_json.h"
#include "mcb/runner/scenario_catalog.h"

namespace mcb::serve::testing {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

DataRoot TestDataRoot() {
  auto root = DataRoot::Find("");
  if (!root.ok()) {
    std::fprintf(stderr, "no data root: %s\n", Describe(root.error()).c_str());
    std::abort();
  }
  return *root;
}

ScenarioCatalog TestCatalog() {
  auto catalog = ScenarioCatalog::Load(ScenarioCatalog::DefaultDir());
  if (!catalog.ok()) {
    std::fprintf(stderr, "no scenario catalog: %s\n", Describe(catalog.error()).c_str());
    std::abort();
  }
  return *catalog;
}

// Candidates, cheapest and most varied first: simulated runs give every trial its own world.
std::vector<json> Candidates() {
  const json rail_filter = {{"type", "ekf"}, {"sensors", {"sonar1", "ir3", "ir4"}}};
  return {
      {{"scenario", {{"robot", "rail"},
                     {"source", {{"type", "simulated"}, {"profile", "enmt482/rail/training1.csv"}}}}},
       {"filter", rail_filter}},
      {{"scenario", "rail-training1"}, {"filter", rail_filter}},
      {{"scenario", {{"robot", "rail"},
                     {"source", {{"type", "recorded"}, {"run", "enmt482/rail/training1.csv"}}}}},
       {"filter", rail_filter}},
      {{"scenario", {{"robot", "planar"},
                     {"source", {{"type", "simulated"}, {"beacons", "enmt482/planar/beacon_map.csv"},
                                 {"path", "enmt482/planar/data.csv"}}}}},
       {"filter", {{"type", "particle"}, {"particles", 200}, {"init", {{"type", "pose"}}}}}},
  };
}

std::string WithTrials(json spec, std::int64_t trials, std::uint64_t seed) {
  spec["version"] = 1;
  spec["name"] = "server-test";
  spec["trials"] = trials;
  spec["seed"] = seed;
  return spec.dump();
}

}  // namespace

TempDir::TempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "mcb-server-XXXXXX").string();
  char* made = mkdtemp(pattern.data());
  if (made == nullptr) std::abort();
  path_ = made;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::optional<std::string> RunnableSpec(std::int64_t trials, std::uint64_t seed) {
  static const std::optional<json> found = [] () -> std::optional<json> {
    const DataRoot data = TestDataRoot();
    const ScenarioCatalog catalog = TestCatalog();
    for (const json& c : Candidates()) {
      auto plan = PlanJob(WithTrials(c, 1, 1), data, catalog);
      if (plan.ok()) return c;
      std::fprintf(stderr, "[server tests] candidate spec not runnable: %s\n",
                   Describe(plan.error()).c_str());
    }
    return std::nullopt;
  }();
  if (!found) return std::nullopt;
  return WithTrials(*found, trials, seed);
}

std::string InvalidSpec() {
  return R"({"version": 1, "scenario": "rail-training1", "filter": {"type": "ekf"}, "trials": 0})";
}

std::string ReferenceResult(const std::string& spec) {
  auto plan = PlanJob(spec, TestDataRoot(), TestCatalog(), ServeOptions::DefaultServeLimits());
  if (!plan.ok()) return "plan failed: " + Describe(plan.error());
  return ResultToJson(RunJob(*plan, RunOptions{}));
}

std::string WithoutLastColumn(const std::string& csv) {
  std::string out;
  std::size_t start = 0;
  while (start < csv.size()) {
    std::size_t end = csv.find('\n', start);
    if (end == std::string::npos) end = csv.size();
    const std::string line = csv.substr(start, end - start);
    out += line.substr(0, line.rfind(',')) + "\n";
    start = end + 1;
  }
  return out;
}

std::string ReferenceCsvWithoutWallTime(const std::string& spec) {
  auto plan = PlanJob(spec, TestDataRoot(), TestCatalog(), ServeOptions::DefaultServeLimits());
  if (!plan.ok()) return "plan failed: " + Describe(plan.error());
  return WithoutLastColumn(TrialsToCsv(RunJob(*plan, RunOptions{})));
}

double SecondsPerTrial() {
  static const double seconds = [] {
    auto spec = RunnableSpec(8, 99);
    if (!spec) return 0.0;
    auto plan = PlanJob(*spec, TestDataRoot(), TestCatalog());
    if (!plan.ok()) return 0.0;
    RunOptions one_thread;
    one_thread.threads = 1;
    const auto start = std::chrono::steady_clock::now();
    RunJob(*plan, one_thread);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 8.0;
  }();
  return seconds;
}

InProcessServer::InProcessServer(ServeOptions options) : options_(std::move(options)) {
  options_.host = "127.0.0.1";
  options_.port = 0;
  db_path_ = (dir_.path() / "var" / "test.db").string();
  options_.db_path = db_path_;
  // Jobs run in worker processes of the real binary (this test binary has no `worker`).
  if (options_.worker_executable == ServeOptions{}.worker_executable)
    options_.worker_executable = std::string(MCB_TEST_MCBENCH);
  // The dashboard's files beside the built binary, as `mcbench serve` finds them.
  if (options_.web_dir.empty()) options_.web_dir = std::string(MCB_BINARY_DIR) + "/web";
  std::string error;
  // The plugins of options.plugin_dirs, loaded here as `mcbench serve --plugin-dir` does.
  FilterRegistry filters = FilterRegistry::BuiltIn();
  if (!options_.plugin_dirs.empty()) {
    auto plugins = LoadPluginDirs({options_.plugin_dirs.begin(), options_.plugin_dirs.end()});
    if (!plugins.ok()) {
      std::fprintf(stderr, "cannot load plugins: %s\n", Describe(plugins.error()).c_str());
      std::abort();
    }
    for (FilterInfo& info : FilterInfos(*plugins))
      if (auto err = filters.Add(std::move(info))) {
        std::fprintf(stderr, "cannot load plugins: %s\n", Describe(*err).c_str());
        std::abort();
      }
  }
  service_ = Service::Create(options_, TestDataRoot(), TestCatalog(), nullptr, &error,
                             std::move(filters));
  if (!service_ || service_->Bind(&error) == 0) {
    std::fprintf(stderr, "cannot start the service: %s\n", error.c_str());
    std::abort();
  }
  service_->RunInBackground();
}

InProcessServer::~InProcessServer() { service_->Stop(); }

httplib::Client InProcessServer::Client() const {
  httplib::Client c("127.0.0.1", service_->port());
  c.set_read_timeout(30, 0);
  return c;
}

ServerProcess::ServerProcess(const std::string& db_path, const std::string& stderr_path,
                             std::vector<std::string> extra_args) {
  int out[2];
  if (pipe(out) != 0) std::abort();
  std::vector<std::string> args = {std::string(MCB_TEST_MCBENCH), "serve", "--port", "0",
                                   "--db", db_path};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  pid_ = fork();
  if (pid_ == 0) {
    dup2(out[1], STDOUT_FILENO);
    const int err = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (err >= 0) dup2(err, STDERR_FILENO);
    close(out[0]);
    close(out[1]);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(out[1]);
  // First stdout line: "listening on http://127.0.0.1:PORT".
  std::string line;
  char c = 0;
  while (read(out[0], &c, 1) == 1 && c != '\n') line += c;
  close(out[0]);
  const auto colon = line.rfind(':');
  if (line.rfind("listening on http://", 0) == 0 && colon != std::string::npos)
    port_ = std::atoi(line.c_str() + colon + 1);
}

ServerProcess::~ServerProcess() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
}

httplib::Client ServerProcess::Client() const {
  httplib::Client c("127.0.0.1", port_);
  c.set_read_timeout(30, 0);
  return c;
}

void ServerProcess::Kill(int signal) {
  if (pid_ > 0) kill(pid_, signal);
}

int ServerProcess::Wait(std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      pid_ = -1;
      return status;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return -1;
}

bool IsFinishedJson(const json& job) {
  const std::string s = job.value("status", "");
  return s == "succeeded" || s == "failed" || s == "cancelled";
}

json WaitForJob(httplib::Client& client, const std::string& id,
                const std::function<bool(const json&)>& done, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  json job;
  while (std::chrono::steady_clock::now() < deadline) {
    auto res = client.Get(("/v1/jobs/" + id).c_str());
    if (res && res->status == 200) {
      job = json::parse(res->body);
      if (done(job)) return job;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return job;
}

httplib::Result PostJob(httplib::Client& client, const std::string& spec,
                        const httplib::Headers& headers) {
  return client.Post("/v1/jobs", headers, spec, "application/json");
}

std::string Submit(httplib::Client& client, const std::string& spec) {
  auto res = PostJob(client, spec);
  if (!res || res->status != 202) {
    ADD_FAILURE() << "submit failed: " << (res ? res->body : "no response");
    return "";
  }
  return nlohmann::json::parse(res->body)["id"];
}

std::string SubmitAndFinish(httplib::Client& client, const std::string& spec,
                            const std::string& status) {
  const std::string id = Submit(client, spec);
  const nlohmann::json job = WaitForJob(client, id, IsFinishedJson, std::chrono::seconds(120));
  EXPECT_EQ(job["status"], status) << job.dump();
  return id;
}

std::string ReadAll(const std::string& path) {
  auto bytes = ReadFileBytes(path, path);
  return bytes.ok() ? *bytes : std::string();
}

double MetricValue(const std::string& metrics_text, const std::string& name) {
  const auto pos = metrics_text.find("\n" + name + " ");
  return pos == std::string::npos ? -1.0 : std::stod(metrics_text.substr(pos + name.size() + 2));
}

}  // namespace mcb::serve::testing
