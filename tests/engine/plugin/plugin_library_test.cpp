#include "mcb/plugin/plugin_library.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace mcb {
namespace {

namespace fs = std::filesystem;

fs::path PluginDir(const std::string& name) { return fs::path(MCB_TEST_PLUGIN_DIR) / name; }
fs::path PluginPath(const std::string& name) { return PluginDir(name) / (name + ".so"); }

// The message of loading test plugin `name`, which must fail with where = its path.
std::string LoadError(const std::string& name) {
  auto loaded = LoadPluginLibrary(PluginPath(name));
  EXPECT_FALSE(loaded.ok());
  if (loaded.ok()) return "";
  EXPECT_EQ(loaded.error().where, PluginPath(name).string());
  EXPECT_EQ(loaded.error().code, "bad_plugin");
  return loaded.error().message;
}

TEST(PluginLibrary, LoadsAGoodPluginAndListsItsEstimatorsAndParamTable) {
  auto loaded = LoadPluginLibrary(PluginPath("good"));
  ASSERT_TRUE(loaded.ok()) << Describe(loaded.error());
  ASSERT_EQ(loaded->estimators.size(), 4u);
  const PluginEstimator& odom = *loaded->estimators[0];
  EXPECT_EQ(odom.type, "odom-echo");
  EXPECT_EQ(odom.robot, "planar");
  EXPECT_EQ(odom.library_path, PluginPath("good").string());
  ASSERT_EQ(odom.params.size(), 4u);
  EXPECT_EQ(odom.params[0].name, "sigma");
  EXPECT_EQ(odom.params[0].unit, "m");
  EXPECT_EQ(odom.params[1].type, ParamType::kEnum);
  EXPECT_EQ(std::get<std::string>(odom.params[1].default_value), "pose");
  EXPECT_EQ(odom.params[2].type, ParamType::kBool);
  EXPECT_EQ(odom.params[3].type, ParamType::kInt);
  EXPECT_EQ(loaded->estimators[1]->type, "rng-echo");
  EXPECT_EQ(loaded->estimators[2]->type, "rail-echo");
  EXPECT_EQ(loaded->estimators[2]->robot, "rail");
  EXPECT_EQ(loaded->estimators[3]->type, "scan-echo");
}

TEST(PluginLibrary, FilterInfosNameTheLibraryAsOrigin) {
  auto loaded = LoadPluginLibrary(PluginPath("good"));
  ASSERT_TRUE(loaded.ok());
  const auto infos = FilterInfos({loaded.value()});
  ASSERT_EQ(infos.size(), 4u);
  EXPECT_EQ(infos[0].type, "odom-echo");
  EXPECT_EQ(infos[0].origin, PluginPath("good").string());
  EXPECT_EQ(infos[0].params.size(), 4u);
  EXPECT_EQ(infos[0].plugin, loaded->estimators[0]);
}

TEST(PluginLibrary, ReportsAFileThatIsNotASharedLibraryWithDlerrorText) {
  const fs::path dir = fs::temp_directory_path() / "mcb_plugin_library_test_garbage";
  fs::create_directories(dir);
  const fs::path path = dir / "garbage.so";
  std::ofstream(path) << "not an ELF file\n";
  auto loaded = LoadPluginLibrary(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.error().where, path.string());
  EXPECT_NE(loaded.error().message.find("cannot load the plugin library: "), std::string::npos);
  EXPECT_NE(loaded.error().message.find("garbage.so"), std::string::npos);  // dlerror's text
  fs::remove_all(dir);
}

TEST(PluginLibrary, ReportsAMissingEntryPoint) {
  EXPECT_NE(LoadError("no_entry").find("does not export the entry point 'mcbench_plugin_init'"),
            std::string::npos);
}

TEST(PluginLibrary, ReportsAnAbiMismatchNamingBothVersions) {
  EXPECT_NE(LoadError("abi_mismatch")
                .find("built for plugin ABI version 99 but this host has version " +
                      std::to_string(MCB_PLUGIN_ABI_VERSION)),
            std::string::npos);
}

TEST(PluginLibrary, ReportsTheEntryPointsErrorMessage) {
  EXPECT_NE(LoadError("init_error").find("mcbench_plugin_init failed: no licence for this host"),
            std::string::npos);
}

TEST(PluginLibrary, RefusesAPluginWithABadParamTable) {
  EXPECT_NE(LoadError("bad_params")
                .find("estimator 'bad-params': parameter 0 'gain' (DOUBLE): min_value = 5 > "
                      "max_value = 2"),
            std::string::npos);
}

TEST(PluginLibrary, RefusesATypeRegisteredTwiceEvenWhenThePluginIgnoresTheRefusal) {
  EXPECT_NE(LoadError("duplicate_type").find("estimator 'twin' (planar) is registered twice"),
            std::string::npos);
}

TEST(PluginDirs, LoadsEveryLibraryOfEachDirectoryInOrder) {
  auto loaded = LoadPluginDirs({PluginDir("nan_cov"), PluginDir("good")});
  ASSERT_TRUE(loaded.ok()) << Describe(loaded.error());
  ASSERT_EQ(loaded->size(), 2u);
  EXPECT_EQ((*loaded)[0].estimators[0]->type, "nan-cov");
  EXPECT_EQ((*loaded)[1].estimators[0]->type, "odom-echo");
}

TEST(PluginDirs, AMissingDirectoryIsAnErrorNamingIt) {
  auto loaded = LoadPluginDirs({PluginDir("no_such_dir")});
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.error().where, PluginDir("no_such_dir").string());
  EXPECT_EQ(loaded.error().code, "bad_plugin");
}

TEST(PluginDirs, ABadLibraryFailsTheLoad) {
  auto loaded = LoadPluginDirs({PluginDir("good"), PluginDir("abi_mismatch")});
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.error().where, PluginPath("abi_mismatch").string());
}

TEST(PluginPath, SplitsOnColonsAndSkipsEmptyEntries) {
  EXPECT_EQ(SplitPluginPath("/a:/b/c::/d:"),
            (std::vector<fs::path>{"/a", "/b/c", "/d"}));
  EXPECT_TRUE(SplitPluginPath("").empty());
}

}  // namespace
}  // namespace mcb
