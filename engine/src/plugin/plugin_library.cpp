#include "mcb/plugin/plugin_library.h"
#include "mcb/plugin/plugin_factories.h"

#include <dlfcn.h>

#include <algorithm>
#include <system_error>

#include "mcb/plugin/host_api.h"

namespace mcb {
namespace {

InputError BadPlugin(const std::string& where, const std::string& message) {
  return InputError{where, message, "bad_plugin"};
}

}  // namespace

FilterInfo ToFilterInfo(std::shared_ptr<const PluginEstimator> estimator) {
  FilterInfo info;
  info.robot = estimator->robot;
  info.type = estimator->type;
  info.doc = estimator->doc;
  info.params = estimator->params;
  info.origin = estimator->library_path;
  if (estimator->robot == "planar") {
    info.make_estimator = PlanarEstimatorMaker([estimator](std::vector<double> params) {
      return PlanarEstimatorFactory(MakePluginPlanarFactory(estimator, std::move(params)));
    });
  } else {
    info.make_estimator = RailEstimatorMaker([estimator](std::vector<double> params) {
      return RailEstimatorFactory(MakePluginRailFactory(estimator, std::move(params)));
    });
  }
  info.plugin = std::move(estimator);
  return info;
}

Expected<LoadedPlugin> LoadPluginLibrary(const std::filesystem::path& path) {
  const std::string where = path.string();
  dlerror();  // clear any stale error
  // A bare file name would make dlopen search the library path, not the current directory.
  const std::string open_path = path.has_parent_path() ? where : "./" + where;
  // Never closed: see the header.
  void* handle = dlopen(open_path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    return BadPlugin(where, std::string("cannot load the plugin library: ") +
                                (why != nullptr ? why : "dlopen failed"));
  }
  void* entry = dlsym(handle, MCB_PLUGIN_ENTRY_NAME);
  if (entry == nullptr)
    return BadPlugin(where, "the library does not export the entry point '" +
                                std::string(MCB_PLUGIN_ENTRY_NAME) +
                                "' (declare it with MCB_PLUGIN_ENTRY)");
  const auto init = reinterpret_cast<mcb_plugin_init_fn>(entry);

  std::uint32_t plugin_abi = 0;
  mcb_registrar registrar;
  registrar.library_path = where;
  registrar.plugin_abi_version = &plugin_abi;
  mcb_error err{};
  mcb_status status = MCB_ERROR;
  try {
    status = init(&HostApi(), &registrar, &plugin_abi, &err);
  } catch (...) {
    return BadPlugin(where, std::string(MCB_PLUGIN_ENTRY_NAME) +
                                " threw an exception across the C ABI");
  }
  if (plugin_abi != MCB_PLUGIN_ABI_VERSION)
    return BadPlugin(where, "the plugin was built for plugin ABI version " +
                                std::to_string(plugin_abi) + " but this host has version " +
                                std::to_string(MCB_PLUGIN_ABI_VERSION) +
                                "; rebuild it against this mcbench");
  if (registrar.error) return *registrar.error;
  if (status != MCB_OK)
    return BadPlugin(where, std::string(MCB_PLUGIN_ENTRY_NAME) +
                                " failed: " + PluginErrorText(err));

  LoadedPlugin plugin;
  plugin.path = where;
  for (auto& e : registrar.estimators)
    plugin.estimators.push_back(std::make_shared<const PluginEstimator>(std::move(e)));
  return plugin;
}

Expected<std::vector<std::filesystem::path>> ListPluginLibraries(
    const std::vector<std::filesystem::path>& dirs) {
  std::vector<std::filesystem::path> all;
  for (const auto& dir : dirs) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
      return BadPlugin(dir.string(), "plugin directory does not exist or is not a directory");
    std::vector<std::filesystem::path> libraries;
    for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end;
         it.increment(ec)) {
      std::error_code type_ec;
      if (it->path().extension() == ".so" && it->is_regular_file(type_ec))
        libraries.push_back(it->path());
    }
    if (ec) return BadPlugin(dir.string(), "cannot list the plugin directory: " + ec.message());
    std::sort(libraries.begin(), libraries.end());
    all.insert(all.end(), libraries.begin(), libraries.end());
  }
  return all;
}

Expected<std::vector<LoadedPlugin>> LoadPluginDirs(
    const std::vector<std::filesystem::path>& dirs) {
  auto libraries = ListPluginLibraries(dirs);
  if (!libraries) return libraries.error();
  std::vector<LoadedPlugin> plugins;
  for (const auto& library : *libraries) {
    auto loaded = LoadPluginLibrary(library);
    if (!loaded) return loaded.error();
    plugins.push_back(std::move(loaded.value()));
  }
  return plugins;
}

std::vector<std::filesystem::path> SplitPluginPath(std::string_view value) {
  std::vector<std::filesystem::path> dirs;
  while (true) {
    const std::size_t colon = value.find(':');
    const std::string_view part = value.substr(0, colon);
    if (!part.empty()) dirs.emplace_back(std::string(part));
    if (colon == std::string_view::npos) break;
    value.remove_prefix(colon + 1);
  }
  return dirs;
}

std::vector<FilterInfo> FilterInfos(const std::vector<LoadedPlugin>& plugins) {
  std::vector<FilterInfo> infos;
  for (const auto& p : plugins)
    for (const auto& e : p.estimators) infos.push_back(ToFilterInfo(e));
  return infos;
}

}  // namespace mcb
