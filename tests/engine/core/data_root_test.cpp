#include "mcb/core/data_root.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace mcb {
namespace {
namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("mcb_data_root_test_" + name + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(DataRoot, FindsTheSharedDataBesideTheCheckout) {
  ::unsetenv("MCBENCH_DATA");
  auto root = DataRoot::Find("");
  ASSERT_TRUE(root.ok()) << Describe(root.error());
  EXPECT_TRUE(fs::exists(root->dir() / "enmt482/rail/calibration.csv"));
}

TEST(DataRoot, FlagBeatsEnvironmentAndMissingDirIsAnError) {
  const fs::path d = TempDir("flag");
  ::setenv("MCBENCH_DATA", "/nonexistent-mcb", 1);
  auto from_flag = DataRoot::Find(d.string());
  ASSERT_TRUE(from_flag.ok());
  EXPECT_EQ(from_flag->dir(), fs::canonical(d));
  auto from_env = DataRoot::Find("");
  ASSERT_FALSE(from_env.ok());
  EXPECT_EQ(from_env.error().where, "$MCBENCH_DATA");
  ::unsetenv("MCBENCH_DATA");
}

TEST(DataRoot, RejectsPathsThatLeaveTheRoot) {
  const fs::path d = TempDir("escape");
  fs::create_directories(d / "inside");
  std::ofstream(d / "inside" / "a.csv") << "x\n1\n";
  std::ofstream(d.parent_path() / "mcb_outside.csv") << "x\n1\n";
  DataRoot root(d);
  EXPECT_TRUE(root.ResolveFile("inside/a.csv", "/scenario/source/run").ok());
  auto up = root.ResolveFile("../mcb_outside.csv", "/scenario/source/run");
  ASSERT_FALSE(up.ok());
  EXPECT_EQ(up.error().where, "/scenario/source/run");
  EXPECT_NE(up.error().message.find("leaves the data root"), std::string::npos);
  EXPECT_FALSE(root.ResolveFile("/etc/passwd", "/x").ok());
  fs::create_directory_symlink(d.parent_path(), d / "link");
  EXPECT_FALSE(root.ResolveFile("link/mcb_outside.csv", "/x").ok());
  auto missing = root.ResolveFile("inside/b.csv", "/x");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("not found"), std::string::npos);
}

TEST(DataRoot, ManifestCatchesAWrongCopyAndNamesTheFile) {
  // A data root whose training1.csv differs from the recorded one listed in data/manifest.json.
  const fs::path d = TempDir("manifest");
  fs::create_directories(d / "enmt482/rail");
  std::ofstream(d / "enmt482/rail/training1.csv") << ",time,range\n0,0.1,0.2\n";
  DataRoot root(d);
  auto file = root.ResolveFile("enmt482/rail/training1.csv", "/scenario/source/run");
  ASSERT_TRUE(file.ok());
  const auto err = root.VerifyAgainstManifest(*file);
  ASSERT_TRUE(err.has_value());
  EXPECT_NE(err->message.find("enmt482/rail/training1.csv"), std::string::npos);
  // The real one passes.
  auto real = DataRoot::Find("");
  ASSERT_TRUE(real.ok());
  auto real_file = real->ResolveFile("enmt482/rail/training1.csv", "/x");
  ASSERT_TRUE(real_file.ok());
  EXPECT_FALSE(real->VerifyAgainstManifest(*real_file).has_value());
}

TEST(DataRoot, DanglingSymlinkOutsideIsRefusedLikeAnExistingOne) {
  // weakly_canonical stops at a missing component, so a link to a missing file outside looked
  // inside ("not found") while a link to an existing one "left the root": the answer told
  // whether the outside file exists. Both must be the same refusal.
  const fs::path d = TempDir("dangling");
  std::ofstream(d.parent_path() / "mcb_exists_outside.csv") << "x\n";
  fs::create_symlink(d.parent_path() / "mcb_exists_outside.csv", d / "to_existing.csv");
  fs::create_symlink(d.parent_path() / "mcb_missing_outside.csv", d / "to_missing.csv");
  fs::create_symlink("../mcb_missing_outside.csv", d / "relative_to_missing.csv");
  DataRoot root(d);
  const auto a = root.ResolveFile("to_existing.csv", "/x");
  const auto b = root.ResolveFile("to_missing.csv", "/x");
  const auto c = root.ResolveFile("relative_to_missing.csv", "/x");
  ASSERT_FALSE(a.ok());
  ASSERT_FALSE(b.ok());
  ASSERT_FALSE(c.ok());
  EXPECT_NE(b.error().message.find("leaves the data root"), std::string::npos) << b.error().message;
  EXPECT_EQ(a.error().message.substr(a.error().message.find('\'', 6)),
            b.error().message.substr(b.error().message.find('\'', 6)));
  EXPECT_NE(c.error().message.find("leaves the data root"), std::string::npos) << c.error().message;
  // A link that stays inside still works, dangling or not.
  std::ofstream(d / "real.csv") << "x\n";
  fs::create_symlink("real.csv", d / "alias.csv");
  EXPECT_TRUE(root.ResolveFile("alias.csv", "/x").ok());
  fs::create_symlink("nothing.csv", d / "alias_missing.csv");
  auto inside_missing = root.ResolveFile("alias_missing.csv", "/x");
  ASSERT_FALSE(inside_missing.ok());
  EXPECT_NE(inside_missing.error().message.find("not found"), std::string::npos);
}

TEST(DataRoot, MessagesNeverShowTheRootsAbsolutePath) {
  const fs::path d = TempDir("abs");
  fs::create_directories(d / "enmt482/rail");
  std::ofstream(d / "enmt482/rail/training1.csv") << ",time,range\n0,0.1,0.2\n";
  DataRoot root(d);
  const std::string abs = root.dir().string();
  for (const char* rel : {"../x.csv", "missing.csv", "enmt482", "enmt482/../../x"}) {
    auto r = root.ResolveFile(rel, "/x");
    ASSERT_FALSE(r.ok()) << rel;
    EXPECT_EQ(r.error().message.find(abs), std::string::npos) << r.error().message;
  }
  auto file = root.ResolveFile("enmt482/rail/training1.csv", "/x");
  ASSERT_TRUE(file.ok());
  const auto err = root.VerifyAgainstManifest(*file);
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->where, "enmt482/rail/training1.csv");
  EXPECT_EQ(err->message.find(abs), std::string::npos) << err->message;
}

TEST(DataRoot, PathWithANulByteIsRefused) {
  const fs::path d = TempDir("nul");
  std::ofstream(d / "a.csv") << "x\n";
  DataRoot root(d);
  auto r = root.ResolveFile(std::string("a.csv\0.txt", 9), "/x");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("NUL"), std::string::npos) << r.error().message;
  EXPECT_EQ(r.error().message.find('\0'), std::string::npos);
}

TEST(Sha256, MatchesFipsExamples) {
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

}  // namespace
}  // namespace mcb
