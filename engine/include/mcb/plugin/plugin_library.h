#pragma once
// Loading estimator plugins (DESIGN.md, "Your own estimator (plugins)";
// include/mcbench/estimator_plugin.h). A plugin library is opened with dlopen(RTLD_NOW |
// RTLD_LOCAL), its entry point `mcbench_plugin_init` is called once with the host function
// table (plugin/host_api.h), and the estimators it registered are returned, validated and copied.
//
// Libraries are never closed (no dlclose): an estimator made from one may live anywhere in the
// process, so the code stays mapped until exit. Loading the same path twice calls its entry
// point again and gives a second, equal set of estimators.
//
// Every failure is an InputError{where = the library's path (or the directory), code =
// "bad_plugin"}: dlopen failed (dlerror's text), no entry point, the plugin's ABI version is not
// the host's (naming both), the entry point returned MCB_ERROR (its message) or threw, a bad
// estimator definition (plugin/estimator_definition.h), or one (robot, type) registered twice.
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mcb/core/input_error.h"
#include "mcb/plugin/plugin_estimator.h"

namespace mcb {

struct LoadedPlugin {
  std::string path;
  // In registration order; shared with the filters registry and the factories.
  std::vector<std::shared_ptr<const PluginEstimator>> estimators;
};

Expected<LoadedPlugin> LoadPluginLibrary(const std::filesystem::path& path);

// The plugin libraries of the directories: every regular file named *.so in each, in directory
// order and then sorted by file name. A directory that does not exist (or is not a directory,
// or cannot be listed) is an error naming it.
Expected<std::vector<std::filesystem::path>> ListPluginLibraries(
    const std::vector<std::filesystem::path>& dirs);

// Loads ListPluginLibraries(dirs) in that order; the first library that fails to load is the
// error.
Expected<std::vector<LoadedPlugin>> LoadPluginDirs(const std::vector<std::filesystem::path>& dirs);

// The directories of a MCBENCH_PLUGIN_PATH value: ':'-separated, empty entries skipped. The
// caller passes the variable's value (or "" when unset); nothing here reads the environment.
std::vector<std::filesystem::path> SplitPluginPath(std::string_view value);

// The registry entries of every estimator of every plugin, in load order.
std::vector<FilterInfo> FilterInfos(const std::vector<LoadedPlugin>& plugins);

}  // namespace mcb
