// The on-disk cache: an entry comes back as stored; a missing, corrupt (truncated, altered) or
// stale (another key's entry, another format) one is not returned; the directory comes from the
// environment.
#include "mcb/core/disk_cache.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace mcb {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteAll(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

class DiskCacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mcb_disk_cache_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(DiskCacheTest, StoredEntryComesBackAndAMissingOneDoesNot) {
  const DiskCache cache(dir_);
  EXPECT_FALSE(cache.Load("kind", "key a").has_value());
  const std::string payload = std::string("line 1\nline 2 with a \0 byte\n", 27);
  ASSERT_TRUE(cache.Store("kind", "key a", payload));
  EXPECT_EQ(cache.Load("kind", "key a"), payload);
  EXPECT_FALSE(cache.Load("kind", "key b").has_value());
  EXPECT_FALSE(cache.Load("other kind", "key a").has_value());
  ASSERT_TRUE(cache.Store("kind", "key a", "replaced"));  // a later store wins
  EXPECT_EQ(cache.Load("kind", "key a"), "replaced");
  ASSERT_TRUE(cache.Store("kind", "empty", ""));
  EXPECT_EQ(cache.Load("kind", "empty"), "");
  // Only the entries are left (no temporary files).
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "kind")) {
    EXPECT_EQ(e.path().extension(), ".entry") << e.path();
    ++files;
  }
  EXPECT_EQ(files, 2);
}

TEST_F(DiskCacheTest, CorruptEntriesAreNotReturned) {
  const DiskCache cache(dir_);
  const std::string payload = "x 0x1.921fb54442d18p+1\npoints 12\n";
  ASSERT_TRUE(cache.Store("kind", "key", payload));
  const fs::path file = cache.EntryPath("kind", "key");
  const std::string good = ReadAll(file);
  // Truncated anywhere, one byte of the payload or header altered, bytes appended: not returned.
  for (std::size_t n : {std::size_t{0}, std::size_t{5}, good.size() / 2, good.size() - 1}) {
    WriteAll(file, good.substr(0, n));
    EXPECT_FALSE(cache.Load("kind", "key").has_value()) << "truncated to " << n;
  }
  for (std::size_t i : {std::size_t{3}, good.find("size") + 5, good.size() - 3}) {
    std::string bad = good;
    bad[i] = bad[i] == '1' ? '2' : '1';
    WriteAll(file, bad);
    EXPECT_FALSE(cache.Load("kind", "key").has_value()) << "byte " << i << " altered";
  }
  WriteAll(file, good + "\n");
  EXPECT_FALSE(cache.Load("kind", "key").has_value());
  WriteAll(file, good);
  EXPECT_EQ(cache.Load("kind", "key"), payload);
}

TEST_F(DiskCacheTest, StaleEntriesAreNotReturned) {
  const DiskCache cache(dir_);
  ASSERT_TRUE(cache.Store("kind", "inputs v1", "old"));
  ASSERT_TRUE(cache.Store("kind", "inputs v2", "new"));
  // The entry of another key at this key's place (as a hash collision or a copied file would be).
  fs::copy_file(cache.EntryPath("kind", "inputs v1"), cache.EntryPath("kind", "inputs v2"),
                fs::copy_options::overwrite_existing);
  EXPECT_FALSE(cache.Load("kind", "inputs v2").has_value());
  EXPECT_EQ(cache.Load("kind", "inputs v1"), "old");
  // Another format version.
  std::string text = ReadAll(cache.EntryPath("kind", "inputs v1"));
  text.replace(text.find(" 1\n"), 3, " 2\n");
  WriteAll(cache.EntryPath("kind", "inputs v1"), text);
  EXPECT_FALSE(cache.Load("kind", "inputs v1").has_value());
}

TEST_F(DiskCacheTest, AnOffOrUnwritableCacheStoresNothing) {
  const DiskCache off;
  EXPECT_FALSE(off.enabled());
  EXPECT_FALSE(off.Store("kind", "key", "v"));
  EXPECT_FALSE(off.Load("kind", "key").has_value());
  fs::create_directories(dir_);
  WriteAll(dir_ / "a_file", "not a directory");
  const DiskCache blocked(dir_ / "a_file");
  EXPECT_FALSE(blocked.Store("kind", "key", "v"));
  EXPECT_FALSE(blocked.Load("kind", "key").has_value());
}

TEST_F(DiskCacheTest, DirectoryComesFromTheEnvironment) {
  auto get = [](const char* name) -> std::string {
    const char* v = std::getenv(name);
    return v == nullptr ? std::string("\x01") : v;
  };
  const std::string saved[] = {get("MCBENCH_CACHE_DIR"), get("XDG_CACHE_HOME"), get("HOME")};
  auto restore = [&] {
    const char* names[] = {"MCBENCH_CACHE_DIR", "XDG_CACHE_HOME", "HOME"};
    for (int i = 0; i < 3; ++i) {
      if (saved[i] == "\x01")
        ::unsetenv(names[i]);
      else
        ::setenv(names[i], saved[i].c_str(), 1);
    }
  };
  ::setenv("MCBENCH_CACHE_DIR", "/tmp/a", 1);
  ::setenv("XDG_CACHE_HOME", "/tmp/x", 1);
  ::setenv("HOME", "/tmp/h", 1);
  EXPECT_EQ(DiskCache::Find().dir(), fs::path("/tmp/a"));
  ::setenv("MCBENCH_CACHE_DIR", "off", 1);
  EXPECT_FALSE(DiskCache::Find().enabled());
  ::unsetenv("MCBENCH_CACHE_DIR");
  EXPECT_EQ(DiskCache::Find().dir(), fs::path("/tmp/x/mcbench"));
  ::unsetenv("XDG_CACHE_HOME");
  EXPECT_EQ(DiskCache::Find().dir(), fs::path("/tmp/h/.cache/mcbench"));
  ::unsetenv("HOME");
  EXPECT_FALSE(DiskCache::Find().enabled());
  restore();
}

}  // namespace
}  // namespace mcb
