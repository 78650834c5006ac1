// Files that open but fail while being read (issue 13): a directory, EIO (/proc/self/mem: its
// offset 0 is never mapped), a FIFO. Each must be an error naming the file as the caller knows
// it, from ReadFileBytes and from every recorded-data reader on top of it, never a silently
// empty or short read (std::ifstream's `buf << in.rdbuf()` gave "" for a directory, and a
// reader then said "no rows" or, for a models file, "not JSON").
#include "mcb/core/file_read.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "mcb/core/csv_table.h"
#include "mcb/robots/planar/beacon_map_reader.h"
#include "mcb/robots/planar/mrclam_reader.h"
#include "mcb/robots/planar/occupancy_grid_reader.h"
#include "mcb/robots/planar/planar_log_reader.h"
#include "mcb/robots/rail/rail_log.h"

namespace mcb {
namespace {

namespace fs = std::filesystem;

class FileRead : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mcb_file_read_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "a_directory.csv");
    ASSERT_EQ(::mkfifo((dir_ / "fifo.csv").c_str(), 0600), 0);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `read` (which opens the FIFO) and says whether it returned within 10 s. If it blocked,
  // a writer opens and closes the FIFO so that the test fails instead of hanging.
  bool ReturnsPromptly(const std::function<void()>& read) {
    std::mutex m;
    std::condition_variable cv;
    bool done = false, unblocked = false;
    std::thread watchdog([&] {
      std::unique_lock lock(m);
      if (cv.wait_for(lock, std::chrono::seconds(10), [&] { return done; })) return;
      unblocked = true;
      const int fd = ::open((dir_ / "fifo.csv").c_str(), O_WRONLY | O_NONBLOCK);
      if (fd >= 0) ::close(fd);
    });
    read();
    {
      std::lock_guard lock(m);
      done = true;
    }
    cv.notify_one();
    watchdog.join();
    return !unblocked;
  }

  fs::path dir_;
};

// The error of `e`: at `where`, saying what went wrong.
void ExpectReadError(const InputError& e, const std::string& where, const std::string& says) {
  EXPECT_EQ(e.where, where) << Describe(e);
  EXPECT_NE(e.message.find(says), std::string::npos) << Describe(e);
  EXPECT_EQ(e.code, "bad_data");
}

TEST_F(FileRead, ReadsARegularFileWholeAcrossManyReads) {
  std::string text;
  for (int i = 0; i < 50000; ++i) text += std::to_string(i) + "\n";  // ~290 kB: several read()s
  std::ofstream(dir_ / "big.txt", std::ios::binary) << text;
  auto bytes = ReadFileBytes(dir_ / "big.txt", "big.txt");
  ASSERT_TRUE(bytes.ok()) << Describe(bytes.error());
  EXPECT_EQ(*bytes, text);
}

TEST_F(FileRead, AMissingFileNamesTheFileAndTheReason) {
  auto bytes = ReadFileBytes(dir_ / "nothing.csv", "runs/nothing.csv");
  ASSERT_FALSE(bytes.ok());
  ExpectReadError(bytes.error(), "runs/nothing.csv", "cannot open the file: No such file or directory");
  EXPECT_EQ(bytes.error().message.find(dir_.string()), std::string::npos) << "no server path shown";
}

TEST_F(FileRead, ADirectoryIsAnErrorNotAnEmptyFile) {
  for (auto mode : {NonRegularFile::kRefuse, NonRegularFile::kRead}) {
    auto bytes = ReadFileBytes(dir_ / "a_directory.csv", "a_directory.csv", mode);
    ASSERT_FALSE(bytes.ok());
    ExpectReadError(bytes.error(), "a_directory.csv", "is a directory");
  }
}

TEST_F(FileRead, AnIoErrorAfterOpenIsAnErrorNotAShortRead) {
  // /proc/self/mem opens (a regular file of size 0) and its first read fails with EIO.
  auto bytes = ReadFileBytes("/proc/self/mem", "mem.csv");
  ASSERT_FALSE(bytes.ok());
  ExpectReadError(bytes.error(), "mem.csv", "cannot read the file after 0 bytes: Input/output error");
}

TEST_F(FileRead, AFifoIsRefusedAtOnceAsADataFile) {
  Expected<std::string> bytes = std::string();
  EXPECT_TRUE(ReturnsPromptly([&] { bytes = ReadFileBytes(dir_ / "fifo.csv", "fifo.csv"); }));
  ASSERT_FALSE(bytes.ok());
  ExpectReadError(bytes.error(), "fifo.csv", "it is a FIFO, not a regular file");
}

TEST_F(FileRead, APipeIsReadWhenTheCallerAllowsIt) {
  // What `mcbench run <(jq ... spec.json)` gives the CLI: a pipe with a writer.
  std::thread writer([&] { std::ofstream(dir_ / "fifo.csv") << "{\"version\": 1}"; });
  auto bytes = ReadFileBytes(dir_ / "fifo.csv", "spec", NonRegularFile::kRead);
  writer.join();
  ASSERT_TRUE(bytes.ok()) << Describe(bytes.error());
  EXPECT_EQ(*bytes, "{\"version\": 1}");
}

// Every recorded-data reader, given a directory, a file failing with EIO and a FIFO.
TEST_F(FileRead, EveryRecordedDataReaderReportsAFailedReadAtTheFile) {
  const std::vector<std::pair<std::string, std::function<std::optional<InputError>(const fs::path&)>>>
      readers = {
          {"rail CSV", [](const fs::path& f) -> std::optional<InputError> {
             auto r = ReadRailLog(f, "data.csv");
             if (r) return std::nullopt;
             return r.error();
           }},
          {"planar CSV", [](const fs::path& f) -> std::optional<InputError> {
             auto r = ReadPlanarLog(f, "data.csv");
             if (r) return std::nullopt;
             return r.error();
           }},
          {"beacon map", [](const fs::path& f) -> std::optional<InputError> {
             auto r = ReadBeaconMap(f, "data.csv");
             if (r) return std::nullopt;
             return r.error();
           }},
          {"CSV table", [](const fs::path& f) -> std::optional<InputError> {
             auto r = CsvTable::Read(f, "data.csv");
             if (r) return std::nullopt;
             return r.error();
           }},
          {"map YAML", [](const fs::path& f) -> std::optional<InputError> {
             auto r = ReadOccupancyGrid(f, "data.csv");
             if (r) return std::nullopt;
             return r.error();
           }},
      };
  for (const auto& reader : readers) {
    SCOPED_TRACE(reader.first);
    const auto& read = reader.second;  // not a structured binding: lambdas capture it (clang 14)
    auto dir = read(dir_ / "a_directory.csv");
    ASSERT_TRUE(dir.has_value());
    ExpectReadError(*dir, "data.csv", "is a directory");
    auto eio = read("/proc/self/mem");
    ASSERT_TRUE(eio.has_value());
    ExpectReadError(*eio, "data.csv", "Input/output error");
    std::optional<InputError> fifo;
    EXPECT_TRUE(ReturnsPromptly([&] { fifo = read(dir_ / "fifo.csv"); }));
    ASSERT_TRUE(fifo.has_value());
    ExpectReadError(*fifo, "data.csv", "FIFO");
  }
}

TEST_F(FileRead, AnMrclamFileThatIsADirectoryIsNamed) {
  fs::create_directories(dir_ / "mrclam" / "Barcodes.dat");
  auto rec = ReadMrclamRecording(dir_ / "mrclam", "utias/MRCLAM1", 1);
  ASSERT_FALSE(rec.ok());
  ExpectReadError(rec.error(), "utias/MRCLAM1/Barcodes.dat", "is a directory");
}

}  // namespace
}  // namespace mcb
