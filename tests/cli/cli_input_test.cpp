// The `mcbench` binary on hostile specs (issue 13): a number beyond the double range aborted
// `mcbench run` (SIGABRT); control characters from a spec were echoed raw into the error line;
// a spec or result that opened but failed while being read (a directory: read() fails with
// EISDIR) was read as empty and reported as "not valid JSON".
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/cli_fixture.h"

namespace {
namespace fs = std::filesystem;

using mcb::testing::CliResult;
using Cli = mcb::testing::CliTest;

bool HasControl(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return (u < 0x20 && c != '\n') || u == 0x7F;
  });
}

TEST_F(Cli, NumberBeyondTheDoubleRangeIsABadSpecNotACrash) {
  const auto spec = Write("huge.json", R"({"version": 1, "scenario": "rail-sim", "trials": 1e99999})");
  const CliResult r = Run("run " + spec.string() + " -o " + (dir_ / "r.json").string());
  EXPECT_EQ(r.exit_code, 2) << r.err;  // exit 2: bad input (README, Command line)
  EXPECT_NE(r.err.find("/trials"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("range of a double"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "r.json"));
}

TEST_F(Cli, ControlCharactersFromTheSpecAreEscapedInTheOneErrorLine) {
  // "\n" would break the one-line rule; ESC [ 2 J would clear the user's terminal.
  const auto spec = Write("ctl.json", R"({"version": 1, "scenario": "x\ny\u001b[2J\u009b31m"})");
  const CliResult r = Run("run " + spec.string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(HasControl(r.err)) << r.err;
  EXPECT_EQ(r.err.find("\xc2\x9b"), std::string::npos) << "C1 CSI reached the terminal";
  EXPECT_NE(r.err.find("unknown scenario \"x\\ny\\x1b[2J\\u009b31m\""), std::string::npos) << r.err;
}

TEST_F(Cli, ControlCharactersInArgumentsAreEscapedToo) {
  const CliResult r = Run("run a.json \"--no-such$(printf '\\033')x\"");  // sh: ESC in argv
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(HasControl(r.err)) << r.err;
  EXPECT_NE(r.err.find("--no-such\\x1bx"), std::string::npos) << r.err;
}

TEST_F(Cli, ASpecOrResultThatFailsWhileBeingReadIsNamedWithTheReason) {
  std::filesystem::create_directories(dir_ / "spec.json");
  const CliResult spec = Run("run " + (dir_ / "spec.json").string());
  EXPECT_EQ(spec.exit_code, 2) << spec.err;
  EXPECT_NE(spec.err.find("spec.json: cannot read the file: it is a directory"), std::string::npos)
      << spec.err;
  // /proc/self/mem opens, then its first read fails with EIO.
  const CliResult gate = Run("gate --baseline /proc/self/mem --current /proc/self/mem");
  EXPECT_EQ(gate.exit_code, 2) << gate.err;
  EXPECT_NE(gate.err.find("/proc/self/mem: cannot read the file after 0 bytes: Input/output error"),
            std::string::npos)
      << gate.err;
}

TEST_F(Cli, ATruncatedResultIsNamedAsEndingInsideTheDocument) {
  const auto spec = Write("s.json", R"({"version": 1, "scenario": "rail-sim", "trials": 2, "seed": 4})");
  ASSERT_EQ(Run("run " + spec.string() + " -o " + (dir_ / "r.json").string() + " --quiet").exit_code, 0);
  const std::string whole = mcb::testing::Slurp(dir_ / "r.json");
  ASSERT_GT(whole.size(), 100u);
  std::ofstream(dir_ / "cut.json", std::ios::binary) << whole.substr(0, whole.size() / 2);
  for (const std::string& command :
       {"merge " + (dir_ / "cut.json").string() + " -o " + (dir_ / "m.json").string(),
        "gate --baseline " + (dir_ / "r.json").string() + " --current " + (dir_ / "cut.json").string()}) {
    const CliResult r = Run(command);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.err;
    EXPECT_NE(r.err.find("cut.json: not valid JSON: the text ends after " +
                         std::to_string(whole.size() / 2) + " bytes, inside the document"),
              std::string::npos)
        << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "m.json"));
}

}  // namespace
