#include "cli_args.h"

namespace mcb::cli {

std::optional<Args> Args::Parse(int argc, char** argv, int first,
                                const std::vector<OptionSpec>& specs, std::string* error) {
  Args args;
  auto find = [&](const std::string& name, char short_name) -> const OptionSpec* {
    for (const auto& s : specs)
      if ((!name.empty() && s.name == name) || (short_name != 0 && s.short_name == short_name))
        return &s;
    return nullptr;
  };
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    if (a.size() < 2 || a[0] != '-' || a == "--") {
      args.positionals_.push_back(a);
      continue;
    }
    std::string name, value;
    bool has_inline = false;
    const OptionSpec* spec = nullptr;
    if (a[1] == '-') {
      name = a.substr(2);
      if (auto eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        has_inline = true;
      }
      spec = find(name, 0);
    } else if (a.size() == 2) {
      spec = find("", a[1]);
    }
    if (spec == nullptr) {
      *error = "unknown option '" + a + "'";
      return std::nullopt;
    }
    if (spec->takes_value && !has_inline) {
      if (i + 1 >= argc) {
        *error = "option '" + a + "' needs a value";
        return std::nullopt;
      }
      value = argv[++i];
    } else if (!spec->takes_value && has_inline) {
      *error = "option '--" + spec->name + "' takes no value";
      return std::nullopt;
    }
    args.values_[spec->name] = spec->takes_value ? value : "1";
    args.all_values_[spec->name].push_back(args.values_[spec->name]);
  }
  return args;
}

std::string Args::Get(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

std::vector<std::string> Args::GetAll(const std::string& name) const {
  auto it = all_values_.find(name);
  return it == all_values_.end() ? std::vector<std::string>() : it->second;
}

}  // namespace mcb::cli
