#pragma once
// Checks every plot spec must pass (docs/dashboard-contract.md): Vega-Lite v5 schema, data
// inline, usermeta agreeing with the Plot, a layer named "primary" whose data rows are the
// counted marks.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mcb/report/plot.h"

namespace mcb::testing {

// The data rows the "primary" layer draws (its own data, else the spec's); null when no layer
// is named "primary".
inline const nlohmann::json* PrimaryRows(const nlohmann::json& spec) {
  if (spec.value("name", "") == "primary") return &spec["data"]["values"];
  if (!spec.contains("layer")) return nullptr;
  for (const auto& layer : spec["layer"])
    if (layer.value("name", "") == "primary")
      return layer.contains("data") ? &layer["data"]["values"] : &spec["data"]["values"];
  return nullptr;
}

inline void ExpectWellFormed(const report::Plot& p) {
  SCOPED_TRACE(p.name);
  const auto spec = nlohmann::json::parse(p.spec_json);
  EXPECT_EQ(spec["$schema"], "https://vega.github.io/schema/vega-lite/v5.json");
  EXPECT_FALSE(spec["title"]["text"].get<std::string>().empty());
  EXPECT_EQ(spec["usermeta"]["mcbench"]["name"], p.name);
  EXPECT_EQ(spec["usermeta"]["mcbench"]["kind"], p.kind);
  EXPECT_EQ(spec["usermeta"]["mcbench"]["marks"].get<std::size_t>(), p.marks);
  EXPECT_EQ(spec["usermeta"]["mcbench"].value("metric", ""), p.metric);
  const nlohmann::json* rows = PrimaryRows(spec);
  ASSERT_NE(rows, nullptr) << "no layer named primary";
  EXPECT_EQ(rows->size(), p.marks);
  EXPECT_GT(p.marks, 0U);
  EXPECT_EQ(p.spec_json.find("\"url\":\"http"), std::string::npos) << "data must be inline";
}

inline std::vector<const report::Plot*> OfKind(const std::vector<report::Plot>& plots,
                                               const std::string& kind) {
  std::vector<const report::Plot*> out;
  for (const auto& p : plots)
    if (p.kind == kind) out.push_back(&p);
  return out;
}

}  // namespace mcb::testing
