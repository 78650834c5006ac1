// Issue 13 item 3 and "Storage faults", on a real full disk: the `mcbench serve` binary keeps
// its database on a small tmpfs, the test fills that file system while a job runs, and the
// job's final transition is refused by SQLite (SQLITE_FULL). The job must not become a ghost
// ("running" in the store while the log says it succeeded): the log holds no transition the
// store does not, the job's status and /metrics show the retried write, and once space is
// freed the job finishes with the uninterrupted result without a restart.
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "serve/sqlite_db.h"
#include "server_test_support.h"

namespace mcb::serve {
namespace {

using nlohmann::json;
using testing::MetricValue;
using testing::ReadAll;
using testing::ServerProcess;
using testing::TempDir;

// The log once it holds every one of `lines` (the service writes a transition's line just after
// the store took it, so a client can see the new state a moment before the line is written), or
// as it is after `timeout`.
std::string WaitForLog(const std::string& path, const std::vector<std::string>& lines,
                       std::chrono::seconds timeout = std::chrono::seconds(10)) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    std::string text = ReadAll(path);
    const bool all = std::all_of(lines.begin(), lines.end(), [&](const std::string& line) {
      return text.find(line) != std::string::npos;
    });
    if (all || std::chrono::steady_clock::now() > until) return text;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

// A tmpfs of `size` mounted at `dir` for the test's life (the suite runs as root, as CI does).
class SmallDisk {
 public:
  SmallDisk(const std::filesystem::path& dir, const std::string& size) : dir_(dir) {
    std::filesystem::create_directories(dir);
    const std::string opts = "size=" + size;
    mounted_ = mount("tmpfs", dir.c_str(), "tmpfs", 0, opts.c_str()) == 0;
    if (!mounted_) error_ = std::strerror(errno);
  }
  ~SmallDisk() {
    if (mounted_) umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& error() const { return error_; }

 private:
  std::filesystem::path dir_;
  bool mounted_ = false;
  std::string error_;
};

// Writes `path` until the file system has no room left; returns the bytes written.
std::size_t FillDisk(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "ab");
  if (f == nullptr) return 0;
  std::setvbuf(f, nullptr, _IONBF, 0);
  const std::string block(4096, 'f');
  std::size_t written = 0;
  while (std::fwrite(block.data(), 1, block.size(), f) == block.size()) written += block.size();
  std::fclose(f);
  return written;
}

std::int64_t TrialsLasting(double seconds) {
  const double per_trial = std::max(1e-5, testing::SecondsPerTrial());
  const double cores = std::max(1u, std::thread::hardware_concurrency());
  return std::clamp<std::int64_t>(static_cast<std::int64_t>(seconds * cores / per_trial), 40, 100'000);
}

TEST(StorageFaults, AFullDiskDelaysTheFinishVisiblyAndTheJobCompletesWhenSpaceReturns) {
  TempDir dir;
  SmallDisk disk(dir.path() / "disk", "16m");
  ASSERT_TRUE(disk.mounted()) << "cannot mount a tmpfs: " << disk.error();
  const std::string db = (dir.path() / "disk" / "jobs.db").string();
  const std::string log = (dir.path() / "serve.log").string();
  const std::string filler = (dir.path() / "disk" / "filler").string();
  const std::string spec = *testing::RunnableSpec(TrialsLasting(3.0), 1313);

  ServerProcess server(db, log);
  ASSERT_GT(server.port(), 0) << ReadAll(log);
  auto client = server.Client();
  const std::string id = testing::Submit(client, spec);
  ASSERT_FALSE(id.empty());
  json job = testing::WaitForJob(client, id, [](const json& j) {
    return testing::IsFinishedJson(j) || j["progress"]["trials_done"].get<std::int64_t>() > 0;
  });
  ASSERT_EQ(job["status"], "running") << "the job finished before the disk was filled";

  {  // Empty the WAL (its file would otherwise be reused without new space), then fill.
    std::string error;
    auto peek = Db::Open(db, &error);
    ASSERT_TRUE(peek.has_value()) << error;
    ASSERT_TRUE(peek->Exec("PRAGMA wal_checkpoint(TRUNCATE);", &error)) << error;
  }
  ASSERT_GT(FillDisk(filler), 0u);

  job = testing::WaitForJob(
      client, id,
      [](const json& j) { return testing::IsFinishedJson(j) || !j["store_error"].is_null(); },
      std::chrono::seconds(120));
  ASSERT_EQ(job["status"], "running") << job.dump();
  ASSERT_TRUE(job["store_error"].is_string()) << job.dump();
  EXPECT_NE(job["store_error"].get<std::string>().find("full"), std::string::npos) << job.dump();
  auto metrics = client.Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_GE(MetricValue(metrics->body, "mcbench_store_write_failures_total"), 1.0);
  EXPECT_EQ(MetricValue(metrics->body, "mcbench_store_writes_retrying"), 1.0);
  // The log does not claim what the store does not hold.
  const std::string claimed = "\"id\":\"" + id + "\",\"from\":\"running\",\"to\":\"succeeded\"";
  EXPECT_EQ(ReadAll(log).find(claimed), std::string::npos);

  std::filesystem::remove(filler);  // space comes back; no restart
  job = testing::WaitForJob(client, id, testing::IsFinishedJson, std::chrono::seconds(60));
  ASSERT_EQ(job["status"], "succeeded") << job.dump();
  EXPECT_TRUE(job["store_error"].is_null());
  const std::string recovered = "\"event\":\"store_recovered\"";
  const std::string text = WaitForLog(log, {claimed, recovered});
  EXPECT_NE(text.find(claimed), std::string::npos) << text;
  EXPECT_NE(text.find(recovered), std::string::npos) << text;
  auto result = client.Get(("/v1/jobs/" + id + "/result").c_str());
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, 200) << result->body;
  EXPECT_EQ(testing::WithoutTiming(result->body), testing::WithoutTiming(testing::ReferenceResult(spec)));
  metrics = client.Get("/metrics");
  EXPECT_EQ(MetricValue(metrics->body, "mcbench_store_writes_retrying"), 0.0);
}

// `mcbench serve` exits 1 with the reason on stderr (and never prints "listening").
void ExpectRefusedStart(const std::string& db, const std::string& log,
                        const std::vector<std::string>& args, const std::string& reason) {
  ServerProcess server(db, log, args);
  EXPECT_EQ(server.port(), 0) << "the service started";
  const int status = server.Wait(std::chrono::seconds(30));
  ASSERT_NE(status, -1);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << "status " << status;
  EXPECT_NE(ReadAll(log).find(reason), std::string::npos) << ReadAll(log);
}

TEST(StoreRefusals, ADamagedStoreAndASecondInstanceAndAPortInUseExitOne) {
  TempDir dir;
  const std::string db = (dir.path() / "jobs.db").string();
  {  // a store with jobs, then garbage over page 2
    ServerProcess server(db, (dir.path() / "first.log").string());
    ASSERT_GT(server.port(), 0);
    auto client = server.Client();
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const std::string id = testing::Submit(client, *testing::RunnableSpec(10, seed));
      testing::WaitForJob(client, id, testing::IsFinishedJson);
    }
    server.Kill(SIGTERM);
    server.Wait(std::chrono::seconds(30));
  }
  {  // while one runs, a second on the same database and one on the same port
    ServerProcess first(db, (dir.path() / "running.log").string());
    ASSERT_GT(first.port(), 0);
    ExpectRefusedStart(db, (dir.path() / "second.log").string(), {}, "in use by another mcbench serve");
    ExpectRefusedStart((dir.path() / "other.db").string(), (dir.path() / "port.log").string(),
                       {"--port", std::to_string(first.port())}, "in use");
  }
  std::string error;
  int page = 4096;
  {
    auto peek = Db::Open(db, &error);
    Statement st = peek->Prepare("PRAGMA page_size");
    if (st.Step()) page = static_cast<int>(st.Int(0));
  }
  {
    std::fstream f(db, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(page + 8);
    for (int i = 0; i < 400; ++i) f.put(static_cast<char>(0x5A ^ (i * 13)));
  }
  ExpectRefusedStart(db, (dir.path() / "damaged.log").string(), {}, "damaged");
}

}  // namespace
}  // namespace mcb::serve
