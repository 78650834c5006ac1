#include "mcb/runner/scenario_catalog.h"

#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "mcb/core/data_root.h"
#include "mcb/core/file_read.h"

namespace mcb {
namespace fs = std::filesystem;

fs::path ScenarioCatalog::DefaultDir() {
  if (const char* env = std::getenv("MCBENCH_SCENARIOS"); env != nullptr && *env != '\0')
    return fs::path(env);
  return SourceDir() / "scenarios";
}

Expected<ScenarioCatalog> ScenarioCatalog::Load(const fs::path& dir) {
  ScenarioCatalog catalog;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    return InputError{dir.string(), "scenario directory not found", "bad_data"};
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    auto text = ReadFileBytes(file, file.string());
    if (!text) return text.error();
    nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
    if (j.is_discarded() || !j.is_object())
      return InputError{file.string(), "scenario file is not a JSON object", "bad_data"};
    ScenarioEntry s;
    s.file = file.string();
    s.name = j.value("name", file.stem().string());
    s.description = j.value("description", "");
    s.robot = j.value("robot", "");
    if (j.contains("recommended_filter")) s.recommended_filter_json = j["recommended_filter"].dump();
    j.erase("name");
    j.erase("description");
    j.erase("recommended_filter");
    s.scenario_json = j.dump();
    catalog.entries_.push_back(std::move(s));
  }
  std::sort(catalog.entries_.begin(), catalog.entries_.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  return catalog;
}

const ScenarioEntry* ScenarioCatalog::Find(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.name == name) return &e;
  return nullptr;
}

std::vector<std::string> ScenarioCatalog::Names() const {
  std::vector<std::string> names;
  for (const auto& e : entries_) names.push_back(e.name);
  return names;
}

}  // namespace mcb
