// The estimators table (filter_registry.h) and filter-type resolution for the point builders.
// FilterRegistry::BuiltIn() is in runner/built_in_filters.cpp (it names every robot).
#include "mcb/runner/filter_registry.h"

#include <algorithm>

#include "core/field_reader.h"
#include "runner/point_builder.h"

namespace mcb {

std::optional<InputError> FilterRegistry::Add(FilterInfo info) {
  if (const FilterInfo* other = Find(info.robot, info.type)) {
    return InputError{info.origin, "filter type \"" + info.type + "\" for the " + info.robot +
                                       " robot is already taken (by " + other->origin + ")",
                      "bad_plugin"};
  }
  filters_.push_back(std::move(info));
  return std::nullopt;
}

const FilterInfo* FilterRegistry::Find(std::string_view robot, std::string_view type) const {
  for (const FilterInfo& f : filters_)
    if (f.robot == robot && f.type == type) return &f;
  return nullptr;
}

std::vector<std::string> FilterRegistry::TypesFor(std::string_view robot) const {
  std::vector<std::string> out;
  for (const FilterInfo& f : filters_)
    if (f.robot == robot) out.push_back(f.type);
  return out;
}

Expected<const FilterInfo*> ResolveFilterType(const nlohmann::json& filter, std::string_view robot,
                                              const FilterRegistry& reg) {
  if (!filter.is_object())
    return InputError{"/filter", "expected an object, got " + JsonTypeName(filter)};
  std::string type;
  {
    FieldReader r(filter, "/filter");
    r.String("type", &type, true);
    if (r.failed()) return *r.Finish();
  }
  if (const FilterInfo* info = reg.Find(robot, type)) return info;
  const std::vector<std::string> types = reg.TypesFor(robot);
  std::string list;
  for (const auto& t : types) list += (list.empty() ? "\"" : ", \"") + t + "\"";
  std::string msg = "unknown filter type \"" + type + "\" for the " + std::string(robot) +
                    " robot; expected one of " + list;
  if (auto near = ClosestMatch(type, types); !near.empty()) msg += " (did you mean \"" + near + "\"?)";
  msg += " (`mcbench filters` lists them, plugins included)";
  return InputError{"/filter/type", msg};
}

FilterRegistry RegistryOf(std::vector<FilterInfo> infos) {
  FilterRegistry r;
  for (FilterInfo& info : infos) r.Add(std::move(info));
  return r;
}

}  // namespace mcb
