// The `mcbench` binary on hostile specs (issue 13): a number beyond the double range aborted
// `mcbench run` (SIGABRT); control characters from a spec were echoed raw into the error line.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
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

}  // namespace
