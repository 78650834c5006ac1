// A plugin library is loaded in a child process first (serve/plugin_probe.h): one whose entry
// point crashes or never returns is an error naming it, and `mcbench serve` (like every
// command that takes --plugin-dir) refuses to start with that error instead of dying or hanging.
#include "serve/plugin_probe.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "server_test_support.h"
#include "support/cli_runner.h"

namespace mcb::serve {
namespace {

std::filesystem::path TestPlugin(const std::string& name) {
  return std::filesystem::path(MCB_TEST_PLUGIN_DIR) / name / (name + ".so");
}

TEST(PluginProbe, AGoodLibraryOrOneWithAnOrdinaryLoadErrorPassesTheProbe) {
  EXPECT_EQ(ProbePluginLibrary(TestPlugin("good")), "");
  // The caller's own load reports an ordinary error with its message.
  EXPECT_EQ(ProbePluginLibrary(TestPlugin("abi_mismatch")), "");
}

// The crash's signal: SIGSEGV, or SIGABRT under AddressSanitizer (abort_on_error=1 in CI: its
// SEGV handler reports and aborts).
bool NamesTheCrash(const std::string& why) {
  return why.find("crashed while loading (SIGSEGV)") != std::string::npos ||
         why.find("crashed while loading (SIGABRT)") != std::string::npos;
}

TEST(PluginProbe, ALibraryWhoseEntryPointCrashesIsNamedWithItsSignal) {
  const std::string why = ProbePluginLibrary(TestPlugin("crash_at_load"));
  EXPECT_TRUE(NamesTheCrash(why)) << why;
}

TEST(PluginProbe, ALibraryWhoseEntryPointNeverReturnsIsKilledAtTheDeadline) {
  const auto start = std::chrono::steady_clock::now();
  const std::string why =
      ProbePluginLibrary(TestPlugin("hang_at_load"), std::chrono::milliseconds(300));
  EXPECT_NE(why.find("did not finish loading within 300 ms"), std::string::npos) << why;
  // Returned at all (the child was killed and reaped), and not before the deadline.
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(300));
}

TEST(PluginProbe, ServeAndRunRefuseACrashingPluginNamingItInsteadOfDying) {
  testing::TempDir dir;
  const std::string plugin_dir = std::string(MCB_TEST_PLUGIN_DIR) + "/crash_at_load";
  for (const std::string& command :
       {"serve --port 0 --db " + (dir.path() / "jobs.db").string(), std::string("filters")}) {
    const auto r = mcb::testing::RunMcbench(command + " --plugin-dir " + plugin_dir, dir.path());
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.err;
    EXPECT_NE(r.err.find("crash_at_load.so: crashed while loading"), std::string::npos)
        << command << ": " << r.err;
    EXPECT_TRUE(NamesTheCrash(r.err)) << command << ": " << r.err;
  }
}

}  // namespace
}  // namespace mcb::serve
