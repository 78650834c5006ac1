#include "cli_common.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "mcb/core/file_read.h"
#include "mcb/plugin/plugin_library.h"
#include "serve/plugin_probe.h"

namespace mcb::cli {

void PrintError(const std::string& command, const std::string& message) {
  std::fprintf(stderr, "mcbench %s: %s\n", command.c_str(), Printable(message).c_str());
}

std::optional<std::string> ReadFile(const std::string& path, std::string* error) {
  // A pipe is fine here (`mcbench run <(jq ... spec.json)`); a directory or a read that fails
  // part way is an error naming the file, never an empty or short spec or result.
  auto bytes = ReadFileBytes(path, path, NonRegularFile::kRead);
  if (!bytes) {
    *error = path + ": " + bytes.error().message;
    return std::nullopt;
  }
  return std::move(*bytes);
}

bool WriteFileAtomic(const std::string& path, const std::string& content, std::string* error) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      *error = "cannot write " + path + ": " + std::strerror(errno);
      return false;
    }
    out << content;
    if (!out.flush()) {
      *error = "cannot write " + path + ": " + std::strerror(errno);
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    *error = "cannot write " + path + ": " + ec.message();
    return false;
  }
  return true;
}

std::optional<long long> ParseIntOption(const std::string& name, const std::string& value,
                                        long long min, long long max, std::string* error) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(value.c_str(), &end, 10);
  if (value.empty() || *end != '\0' || errno != 0 || v < min || v > max) {
    *error = "option --" + name + " expects an integer from " + std::to_string(min) + " to " +
             std::to_string(max) + ", got \"" + value + "\"";
    return std::nullopt;
  }
  return v;
}

std::optional<DataRoot> LoadDataRoot(const std::string& flag, std::string* error) {
  auto root = DataRoot::Find(flag);
  if (!root.ok()) {
    *error = Describe(root.error());
    return std::nullopt;
  }
  return *root;
}

std::optional<ScenarioCatalog> LoadCatalog(std::string* error) {
  auto catalog = ScenarioCatalog::Load(ScenarioCatalog::DefaultDir());
  if (!catalog.ok()) {
    *error = Describe(catalog.error());
    return std::nullopt;
  }
  return *catalog;
}

std::optional<JobPlan> LoadPlan(const std::string& spec_path, const std::string& data_flag,
                                const FilterRegistry& filters, std::string* error) {
  auto text = ReadFile(spec_path, error);
  auto data = text ? LoadDataRoot(data_flag, error) : std::nullopt;
  auto catalog = data ? LoadCatalog(error) : std::nullopt;
  if (!catalog) return std::nullopt;
  DataCache cache(DiskCache::Find());  // the lab grid's alignment is computed once per input
  auto plan = PlanJob(*text, *data, *catalog, JobLimits{}, cache, &filters);
  if (!plan.ok()) {
    *error = "bad spec " + spec_path + ": " + Describe(plan.error());
    return std::nullopt;
  }
  return std::move(*plan);
}

std::optional<FilterRegistry> LoadFilters(const std::vector<std::string>& dirs,
                                          std::string* error) {
  std::vector<std::filesystem::path> paths(dirs.begin(), dirs.end());
  const char* env = std::getenv("MCBENCH_PLUGIN_PATH");
  for (auto& p : SplitPluginPath(env != nullptr ? env : "")) paths.push_back(std::move(p));
  FilterRegistry registry = FilterRegistry::BuiltIn();
  if (paths.empty()) return registry;
  // Each library is loaded in a child process first: one that crashes or hangs while loading is
  // an error naming it, not the end of this process (serve/plugin_probe.h).
  auto libraries = ListPluginLibraries(paths);
  if (!libraries) {
    *error = "cannot load plugins: " + Describe(libraries.error());
    return std::nullopt;
  }
  for (const auto& library : *libraries) {
    if (std::string why = serve::ProbePluginLibrary(library); !why.empty()) {
      *error = "cannot load plugins: " + library.string() + ": " + why;
      return std::nullopt;
    }
  }
  auto plugins = LoadPluginDirs(paths);
  if (!plugins.ok()) {
    *error = "cannot load plugins: " + Describe(plugins.error());
    return std::nullopt;
  }
  for (FilterInfo& info : FilterInfos(*plugins)) {
    if (auto err = registry.Add(std::move(info))) {
      *error = "cannot load plugins: " + Describe(*err);
      return std::nullopt;
    }
  }
  return registry;
}

}  // namespace mcb::cli
