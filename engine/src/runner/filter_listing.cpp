// Listings of the filters table (filter_listing.h).
#include "mcb/runner/filter_listing.h"

#include <nlohmann/json.hpp>

namespace mcb {
namespace {

nlohmann::ordered_json DefaultJson(const ParamDef& d) {
  const ParamValue& v = d.default_value;
  if (const double* x = std::get_if<double>(&v)) {
    if (d.type == ParamType::kInt) return static_cast<std::int64_t>(*x);
    return *x;
  }
  if (const bool* b = std::get_if<bool>(&v)) return *b;
  if (const std::string* s = std::get_if<std::string>(&v)) return *s;
  if (const auto* l = std::get_if<std::vector<double>>(&v)) return *l;
  return std::get<std::vector<std::string>>(v);
}

std::string Escape(std::string s) {  // Markdown table cells
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

std::string FiltersJson(const FilterRegistry& registry) {
  nlohmann::ordered_json filters = nlohmann::ordered_json::array();
  for (const FilterInfo& f : registry.all()) {
    nlohmann::ordered_json params = nlohmann::ordered_json::array();
    for (const ParamDef& d : f.params) {
      nlohmann::ordered_json p;
      p["name"] = d.name;
      p["type"] = ParamTypeName(d.type, d.size);
      p["default"] = DefaultJson(d);
      if (d.type == ParamType::kDouble || d.type == ParamType::kInt ||
          d.type == ParamType::kDoubleList) {
        p["min"] = d.min;
        p["max"] = d.max;
      }
      if (d.type == ParamType::kDoubleList) p["size"] = d.size;
      if (!d.enum_values.empty()) p["values"] = d.enum_values;
      p["unit"] = d.unit;
      p["doc"] = d.doc;
      params.push_back(std::move(p));
    }
    filters.push_back({{"robot", f.robot}, {"type", f.type}, {"doc", f.doc}, {"origin", f.origin},
                       {"parameters", std::move(params)}});
  }
  return nlohmann::ordered_json{{"filters", std::move(filters)}}.dump(2) + "\n";
}

std::string FiltersMarkdown(const FilterRegistry& registry) {
  std::string out;
  for (const FilterInfo& f : registry.all()) {
    out += "#### " + f.robot + " `" + f.type + "`";
    if (f.origin != "built-in") out += " (" + f.origin + ")";
    out += "\n\n" + f.doc + "\n\n| field | type | default | range | unit | meaning |\n";
    out += "|---|---|---|---|---|---|\n";
    for (const ParamDef& d : f.params) {
      out += "| `" + d.name + "` | " + ParamTypeName(d.type, d.size) + " | `" + DefaultText(d) +
             "` | " + Escape(RangeText(d)) + " | " + Escape(d.unit) + " | " + Escape(d.doc) +
             " |\n";
    }
    out += "\n";
  }
  return out;
}

std::string FiltersText(const FilterRegistry& registry) {
  std::string out;
  for (const FilterInfo& f : registry.all()) {
    out += f.robot + " " + f.type + "  (" + f.origin + ")  " + f.doc + "\n";
    for (const ParamDef& d : f.params) {
      std::string line = "    " + d.name;
      line.resize(std::max<std::size_t>(line.size() + 1, 34), ' ');
      line += DefaultText(d);
      line.resize(std::max<std::size_t>(line.size() + 1, 56), ' ');
      line += RangeText(d);
      if (!d.unit.empty()) line += " " + d.unit;
      out += line + "\n";
    }
  }
  return out;
}

}  // namespace mcb
