#pragma once
// The bundled scenarios: every scenarios/*.json file of the checkout (or of $MCBENCH_SCENARIOS).
// A scenario file is {"name", "description", "robot", "source", ...}; `recommended_filter` is the
// filter a job uses when its spec names none.
#include <filesystem>
#include <string>
#include <vector>

#include "mcb/core/input_error.h"

namespace mcb {

struct ScenarioEntry {
  std::string name;
  std::string description;
  std::string robot;
  std::string file;             // path of the scenario file
  std::string scenario_json;    // the scenario object without name/description/recommended_filter
  std::string recommended_filter_json;  // "" when none
};

class ScenarioCatalog {
 public:
  // Loads every *.json in `dir`; a malformed file is an error that names it.
  static Expected<ScenarioCatalog> Load(const std::filesystem::path& dir);
  // $MCBENCH_SCENARIOS, else <checkout>/scenarios.
  static std::filesystem::path DefaultDir();

  const std::vector<ScenarioEntry>& entries() const { return entries_; }
  const ScenarioEntry* Find(const std::string& name) const;
  std::vector<std::string> Names() const;

 private:
  std::vector<ScenarioEntry> entries_;  // sorted by name
};

}  // namespace mcb
