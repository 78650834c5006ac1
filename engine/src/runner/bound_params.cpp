// Non-template parts of bound parameter tables: enum and name-set reading, plugin tables.
#include "runner/bound_params.h"

#include <algorithm>

namespace mcb {

void ReadEnumIndex(FieldReader& r, std::string_view key, const std::vector<std::string>& names,
                   int* index) {
  const nlohmann::json* v = r.Raw(key);
  r.Accept(key);
  if (v == nullptr || r.failed()) return;
  std::string expected;
  for (const auto& n : names) expected += (expected.empty() ? "\"" : ", \"") + n + "\"";
  if (!v->is_string()) {
    r.Fail(key, "expected one of " + expected + ", got " + JsonTypeName(*v));
    return;
  }
  const auto& s = v->get_ref<const std::string&>();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == s) {
      *index = static_cast<int>(i);
      return;
    }
  }
  std::string msg = "unknown value \"" + s + "\"; expected one of " + expected;
  if (auto near = ClosestMatch(s, names); !near.empty()) msg += " (did you mean \"" + near + "\"?)";
  r.Fail(key, msg);
}

void ReadNameSet(FieldReader& r, std::string_view key, const std::vector<std::string>& names,
                 std::vector<int>* indices) {
  std::vector<std::string> given;
  r.StringList(key, &given);
  if (r.failed()) return;
  std::string all;
  for (std::size_t i = 0; i < names.size(); ++i)
    all += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  indices->clear();
  for (std::size_t i = 0; i < given.size(); ++i) {
    const auto it = std::find(names.begin(), names.end(), given[i]);
    if (it == names.end()) {
      std::string msg = "unknown " + std::string(key == "sensors" ? "sensor" : "value") + " \"" +
                        given[i] + "\"; expected " + all;
      if (auto near = ClosestMatch(given[i], names); !near.empty())
        msg += " (did you mean \"" + near + "\"?)";
      r.FailAt(key, i, msg);
      return;
    }
    const int k = static_cast<int>(it - names.begin());
    if (std::find(indices->begin(), indices->end(), k) != indices->end()) {
      r.FailAt(key, i, "\"" + given[i] + "\" is listed twice");
      return;
    }
    indices->push_back(k);
  }
}

void ReadPluginParams(FieldReader& r, const ParamTable& table, std::vector<double>* values) {
  *values = PluginDefaults(table);
  for (std::size_t i = 0; i < table.size() && !r.failed(); ++i) {
    const ParamDef& d = table[i];
    double& out = (*values)[i];
    switch (d.type) {
      case ParamType::kDouble: r.Double(d.name, &out, d.min, d.max); break;
      case ParamType::kInt: {
        std::int64_t v = static_cast<std::int64_t>(out);
        r.Int(d.name, &v, static_cast<std::int64_t>(d.min), static_cast<std::int64_t>(d.max));
        out = static_cast<double>(v);
        break;
      }
      case ParamType::kBool: {
        bool v = out != 0.0;
        r.Bool(d.name, &v);
        out = v ? 1.0 : 0.0;
        break;
      }
      case ParamType::kEnum: {
        int k = static_cast<int>(out);
        ReadEnumIndex(r, d.name, d.enum_values, &k);
        out = k;
        break;
      }
      case ParamType::kDoubleList:
      case ParamType::kStringList:
        r.Fail(d.name, "list parameters are not supported for plugin estimators");
        break;
    }
  }
}

std::vector<double> PluginDefaults(const ParamTable& table) {
  std::vector<double> out;
  for (const ParamDef& d : table) {
    if (const double* v = std::get_if<double>(&d.default_value)) {
      out.push_back(*v);
    } else if (const bool* b = std::get_if<bool>(&d.default_value)) {
      out.push_back(*b ? 1.0 : 0.0);
    } else if (const std::string* s = std::get_if<std::string>(&d.default_value)) {
      const auto it = std::find(d.enum_values.begin(), d.enum_values.end(), *s);
      out.push_back(static_cast<double>(it - d.enum_values.begin()));
    } else {
      out.push_back(0.0);
    }
  }
  return out;
}

}  // namespace mcb
