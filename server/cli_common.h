#pragma once
// Helpers the CLI subcommands share: reading files, writing outputs atomically, parsing
// numeric options, loading the data root and scenario catalog with clear errors.
#include <optional>
#include <string>
#include <vector>

#include "mcb/core/data_root.h"
#include "mcb/core/printable.h"
#include "mcb/runner/filter_registry.h"
#include "mcb/runner/job_spec.h"
#include "mcb/runner/scenario_catalog.h"

namespace mcb::cli {

// Prints "mcbench COMMAND: MESSAGE" as one line on stderr, with every control character and
// invalid UTF-8 byte of the message escaped (mcb/core/printable.h): messages echo user input
// (spec strings, paths, arguments), which must not break the line or reach the terminal raw.
void PrintError(const std::string& command, const std::string& message);

// Whole file, or nullopt with *error set ("spec.json: cannot open the file: No such file or
// directory"; ReadFileBytes: a directory or a read failing part way is an error too).
std::optional<std::string> ReadFile(const std::string& path, std::string* error);
// Writes via a temporary file and rename, so a reader never sees half a file.
bool WriteFileAtomic(const std::string& path, const std::string& content, std::string* error);
// A positive integer option value in [min, max], or nullopt with *error naming the option.
std::optional<long long> ParseIntOption(const std::string& name, const std::string& value,
                                        long long min, long long max, std::string* error);
std::optional<DataRoot> LoadDataRoot(const std::string& flag, std::string* error);
std::optional<ScenarioCatalog> LoadCatalog(std::string* error);
// Reads SPEC.json, finds the data root and the catalog, and plans the job. On failure *error is
// the one-line message ("bad spec spec.json: /filter/particles: ...") and the exit code is 2.
std::optional<JobPlan> LoadPlan(const std::string& spec_path, const std::string& data_flag,
                                const FilterRegistry& filters, std::string* error);

// The `--plugin-dir DIR` option (repeatable) that run, trace, serve and filters take.
inline constexpr const char* kPluginDirOption = "plugin-dir";
// The built-in filters plus the plugins in `dirs` and then in $MCBENCH_PLUGIN_PATH
// (':'-separated). On failure *error names the library or directory and what is wrong.
std::optional<FilterRegistry> LoadFilters(const std::vector<std::string>& dirs,
                                          std::string* error);

}  // namespace mcb::cli
