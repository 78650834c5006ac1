#pragma once
// The text of README.md between two marker lines, for tests that check a generated README table
// against the code it is generated from (`mcbench filters --markdown`, `mcbench metrics
// --markdown`). The checkout is found through MCB_SOURCE_DIR, as every test finds it.
#include <gtest/gtest.h>

#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

namespace mcb::testing {

// The lines after `begin` (a whole line, newline included) up to `end`; nullopt with a test
// failure naming the missing marker.
inline std::optional<std::string> ReadmeSection(std::string_view begin, std::string_view end) {
  std::ifstream in(std::string(MCB_SOURCE_DIR) + "/README.md");
  if (!in) {
    ADD_FAILURE() << "README.md not found below MCB_SOURCE_DIR";
    return std::nullopt;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string readme = ss.str();
  const auto b = readme.find(begin);
  if (b == std::string::npos) {
    ADD_FAILURE() << "README.md lacks the marker " << begin;
    return std::nullopt;
  }
  const auto start = b + begin.size();
  const auto e = readme.find(end, start);
  if (e == std::string::npos) {
    ADD_FAILURE() << "README.md lacks the marker " << end;
    return std::nullopt;
  }
  return readme.substr(start, e - start);
}

}  // namespace mcb::testing
