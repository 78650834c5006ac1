#pragma once
// Parameter tables: the one description of an estimator's parameters, from which spec
// validation (with "did you mean"), sweepable paths, `mcbench filters [--json]`,
// GET /v1/filters and the README's parameter tables are all derived. Built-in filters and
// plugins (include/mcbench/estimator_plugin.h, mcb_param_def) describe their parameters the
// same way, so a plugin's parameters are validated, swept and listed exactly like a built-in's.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace mcb {

enum class ParamType {
  kDouble,      // a number in [min, max]
  kInt,         // an integer in [min, max]
  kBool,
  kEnum,        // one of enum_values
  kDoubleList,  // exactly `size` numbers, each in [min, max]
  kStringList,  // any subset of enum_values, each at most once
};

// "number", "integer", "boolean", "enum", "number[3]", "string list".
std::string ParamTypeName(ParamType type, int size = 0);

// A parameter's value: double (kDouble, kInt), bool, string (kEnum), or a list.
using ParamValue = std::variant<double, bool, std::string, std::vector<double>,
                                std::vector<std::string>>;

struct ParamDef {
  std::string name;  // dotted below the filter object for nested fields, e.g. "init.type"
  ParamType type = ParamType::kDouble;
  ParamValue default_value = 0.0;
  double min = 0.0, max = 0.0;            // kDouble, kInt, kDoubleList
  int size = 0;                           // kDoubleList
  std::vector<std::string> enum_values;   // kEnum, kStringList
  std::string unit;                       // "m", "rad", ... or ""
  std::string doc;                        // one line
};

using ParamTable = std::vector<ParamDef>;

// The default as the JSON text a spec would write ("1000", "\"systematic\"", "[0.1, 0.1, 0.05]").
std::string DefaultText(const ParamDef& def);
// The range or the choices as text ("1 .. 1000000", "systematic | multinomial").
std::string RangeText(const ParamDef& def);

}  // namespace mcb
