#include "mcb/plugin/estimator_definition.h"

#include <cmath>
#include <set>

namespace mcb {
namespace {

bool IsLowerOrDigit(char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'); }

// [a-z][a-z0-9_]* plus any of `extra` after the first character.
bool IsName(const std::string& s, const std::string& extra) {
  if (s.empty() || !(s[0] >= 'a' && s[0] <= 'z')) return false;
  for (char c : s)
    if (!IsLowerOrDigit(c) && c != '_' && extra.find(c) == std::string::npos) return false;
  return true;
}

std::string Str(const char* s) { return s == nullptr ? std::string() : std::string(s); }

const char* TypeLabel(mcb_param_type t) {
  switch (t) {
    case MCB_PARAM_DOUBLE: return "DOUBLE";
    case MCB_PARAM_INT: return "INT";
    case MCB_PARAM_BOOL: return "BOOL";
    case MCB_PARAM_ENUM: return "ENUM";
  }
  return "?";
}

// Converts row `p` (already named `label` for messages); an error message or "".
std::string CopyParam(const mcb_param_def& p, const std::string& label, ParamDef* out) {
  out->name = p.name;
  out->unit = Str(p.unit);
  out->doc = Str(p.doc);
  const double d = p.default_value;
  switch (p.type) {
    case MCB_PARAM_DOUBLE:
    case MCB_PARAM_INT: {
      const bool is_int = p.type == MCB_PARAM_INT;
      out->type = is_int ? ParamType::kInt : ParamType::kDouble;
      if (!std::isfinite(p.min_value) || !std::isfinite(p.max_value))
        return label + ": bounds [" + Num(p.min_value) + ", " + Num(p.max_value) +
               "] must be finite";
      if (!(p.min_value <= p.max_value))
        return label + ": min_value = " + Num(p.min_value) + " > max_value = " +
               Num(p.max_value) + "; must be min <= max";
      if (!(d >= p.min_value && d <= p.max_value))
        return label + ": default_value = " + Num(d) + " is outside [" + Num(p.min_value) +
               ", " + Num(p.max_value) + "]";
      if (is_int && d != std::floor(d))
        return label + ": INT default_value = " + Num(d) + " is not an integer";
      out->min = p.min_value;
      out->max = p.max_value;
      out->default_value = d;
      return "";
    }
    case MCB_PARAM_BOOL:
      out->type = ParamType::kBool;
      if (!(d == 0.0 || d == 1.0))
        return label + ": BOOL default_value = " + Num(d) + "; must be 0 or 1";
      out->default_value = d == 1.0;
      return "";
    case MCB_PARAM_ENUM: {
      out->type = ParamType::kEnum;
      if (p.enum_values == nullptr || p.enum_values[0] == nullptr)
        return label + ": ENUM has no enum_values; it needs at least one (NULL-terminated)";
      std::set<std::string> seen;
      for (const char* const* v = p.enum_values; *v != nullptr; ++v) {
        const std::string value = *v;
        if (value.empty()) return label + ": enum value " + std::to_string(v - p.enum_values) +
                                  " is empty";
        if (!seen.insert(value).second)
          return label + ": enum value '" + value + "' appears twice";
        out->enum_values.push_back(value);
      }
      const double n = static_cast<double>(out->enum_values.size());
      if (!(d >= 0.0 && d < n && d == std::floor(d)))
        return label + ": ENUM default_value = " + Num(d) + " is not an index of its " +
               std::to_string(out->enum_values.size()) + " enum_values";
      out->default_value = out->enum_values[static_cast<std::size_t>(d)];
      return "";
    }
  }
  return label + ": type = " + std::to_string(static_cast<int>(p.type)) +
         " is not DOUBLE (0), INT (1), BOOL (2) or ENUM (3)";
}

}  // namespace

Expected<PluginEstimator> CopyEstimatorDefinition(const mcb_estimator_def& def,
                                                  const std::string& library_path) {
  auto fail = [&](const std::string& message) {
    return InputError{library_path, message, "bad_plugin"};
  };
  PluginEstimator e;
  e.library_path = library_path;
  if (def.type_name == nullptr) return fail("an estimator has a null type_name");
  e.type = def.type_name;
  const std::string who = "estimator '" + e.type + "'";
  if (!IsName(e.type, "-"))
    return fail(who + ": type_name must match [a-z][a-z0-9_-]*");
  if (def.robot == MCB_ROBOT_RAIL) {
    e.robot = "rail";
  } else if (def.robot == MCB_ROBOT_PLANAR) {
    e.robot = "planar";
  } else {
    return fail(who + ": robot = " + std::to_string(def.robot) +
                " is not MCB_ROBOT_RAIL (1) or MCB_ROBOT_PLANAR (2)");
  }
  e.robot_id = static_cast<mcb_robot>(def.robot);
  e.doc = Str(def.doc);
  if (def.create == nullptr) return fail(who + ": create is null");
  if (def.step == nullptr) return fail(who + ": step is null");
  if (def.destroy == nullptr) return fail(who + ": destroy is null");
  e.create = def.create;
  e.step = def.step;
  e.destroy = def.destroy;
  if (def.param_count > 0 && def.params == nullptr)
    return fail(who + ": params is null but param_count = " + std::to_string(def.param_count));
  std::set<std::string> names;
  for (std::uint32_t i = 0; i < def.param_count; ++i) {
    const mcb_param_def& p = def.params[i];
    std::string label = who + ": parameter " + std::to_string(i);
    if (p.name == nullptr) return fail(label + " has a null name");
    const std::string name = p.name;
    label += " '" + name + "'";
    if (!IsName(name, "")) return fail(label + ": name must match [a-z][a-z0-9_]*");
    if (name == "type") return fail(label + ": the name 'type' is reserved (filter.type)");
    if (!names.insert(name).second) return fail(label + ": the name appears twice in the table");
    ParamDef out;
    const std::string error = CopyParam(p, label + " (" + TypeLabel(p.type) + ")", &out);
    if (!error.empty()) return fail(error);
    e.params.push_back(std::move(out));
  }
  return e;
}

}  // namespace mcb
