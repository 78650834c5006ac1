#pragma once
// Result comparison outside the members that may differ between two runs of one job ("timing"
// and "engine", top level and per point): equal strings mean byte-identical documents
// otherwise (the determinism contract, DESIGN.md).
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

namespace mcb::testing {

// The document without its "timing" and "engine" members, re-dumped in document order.
inline std::string WithoutTiming(nlohmann::ordered_json doc) {
  doc.erase("timing");
  doc.erase("engine");
  if (doc.contains("points"))
    for (auto& p : doc["points"]) p.erase("timing");
  return doc.dump();
}

// The same for a parsed document (an exact match, so that a nlohmann::json argument is not
// ambiguous between the other two).
inline std::string WithoutTiming(const nlohmann::json& doc) {
  return WithoutTiming(nlohmann::ordered_json(doc));
}

// The same for a result's text; text that is not JSON comes back marked as such (so that it
// never compares equal to a result).
inline std::string WithoutTiming(const std::string& result_json) {
  auto doc = nlohmann::ordered_json::parse(result_json, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return "not JSON: " + result_json.substr(0, 200);
  return WithoutTiming(std::move(doc));
}

}  // namespace mcb::testing
