#pragma once
// The filters table as users see it: `mcbench filters` (text), `mcbench filters --json` and
// GET /v1/filters (JSON), and the README's parameter tables (Markdown, `--markdown`; a test
// fails when README.md and this output differ).
#include <string>

#include "mcb/runner/filter_registry.h"

namespace mcb {

// {"filters": [{"robot", "type", "doc", "origin", "parameters": [{"name", "type", "default",
//   "min", "max" (numbers), "values" (enums), "size" (lists), "unit", "doc"}]}]}
std::string FiltersJson(const FilterRegistry& registry);
// One Markdown table per filter, headed "#### robot `type`".
std::string FiltersMarkdown(const FilterRegistry& registry);
// A compact listing: one line per filter, then its parameters indented.
std::string FiltersText(const FilterRegistry& registry);

}  // namespace mcb
