#pragma once
// Command-line arguments of one subcommand: positionals and --options, checked against the
// options the subcommand declares. `--name value` and `--name=value` both work.
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace mcb::cli {

struct OptionSpec {
  std::string name;       // without dashes: "output"
  char short_name = 0;    // 'o', or 0
  bool takes_value = true;
};

class Args {
 public:
  // Parses argv[first..argc). On error returns nullopt and sets *error to a one-line message.
  static std::optional<Args> Parse(int argc, char** argv, int first,
                                   const std::vector<OptionSpec>& specs, std::string* error);
  const std::vector<std::string>& positionals() const { return positionals_; }
  bool Has(const std::string& name) const { return values_.count(name) > 0; }
  std::string Get(const std::string& name, const std::string& fallback = "") const;
  // Every value of a repeatable option, in command-line order (Get() gives the last).
  std::vector<std::string> GetAll(const std::string& name) const;

 private:
  std::vector<std::string> positionals_;
  std::map<std::string, std::string> values_;
  std::map<std::string, std::vector<std::string>> all_values_;
};

// Exit codes shared by every subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  // e.g. gate regression, I/O failure
inline constexpr int kExitBadInput = 2;  // bad spec, bad arguments, bad data

}  // namespace mcb::cli
