// Text forms of parameter-table rows, for listings, the README and error messages.
#include "mcb/runner/param_table.h"

#include "mcb/core/input_error.h"

namespace mcb {
namespace {

std::string Join(const std::vector<std::string>& items, const char* sep, bool quote) {
  std::string out;
  for (const auto& s : items) {
    if (!out.empty()) out += sep;
    out += quote ? "\"" + s + "\"" : s;
  }
  return out;
}

}  // namespace

std::string ParamTypeName(ParamType type, int size) {
  switch (type) {
    case ParamType::kDouble: return "number";
    case ParamType::kInt: return "integer";
    case ParamType::kBool: return "boolean";
    case ParamType::kEnum: return "enum";
    case ParamType::kDoubleList: return "number[" + std::to_string(size) + "]";
    case ParamType::kStringList: return "string list";
  }
  return "unknown";
}

std::string DefaultText(const ParamDef& def) {
  const ParamValue& v = def.default_value;
  if (const double* d = std::get_if<double>(&v)) return Num(*d);
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const std::string* s = std::get_if<std::string>(&v)) return "\"" + *s + "\"";
  if (const auto* list = std::get_if<std::vector<double>>(&v)) {
    std::string out = "[";
    for (std::size_t i = 0; i < list->size(); ++i) out += (i ? ", " : "") + Num((*list)[i]);
    return out + "]";
  }
  return "[" + Join(std::get<std::vector<std::string>>(v), ", ", true) + "]";
}

std::string RangeText(const ParamDef& def) {
  switch (def.type) {
    case ParamType::kDouble:
    case ParamType::kInt:
    case ParamType::kDoubleList: return Num(def.min) + " .. " + Num(def.max);
    case ParamType::kBool: return "true | false";
    case ParamType::kEnum: return Join(def.enum_values, " | ", false);
    case ParamType::kStringList: return "any of " + Join(def.enum_values, " ", false);
  }
  return "";
}

}  // namespace mcb
