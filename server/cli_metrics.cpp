// `mcbench metrics [--json] [--markdown]`: the metric table (mcb/stats/metric_table.h). The
// Markdown form is the table in README.md "CI gate" (a test checks they agree).
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_args.h"
#include "cli_common.h"
#include "commands.h"
#include "mcb/stats/metric_table.h"

namespace mcb::cli {
namespace {

std::string_view KindText(MetricKind k) {
  switch (k) {
    case MetricKind::kTrial: return "trial";
    case MetricKind::kFailure: return "failure";
    case MetricKind::kTiming: return "timing";
  }
  return "";
}

}  // namespace

int MetricsCommand(int argc, char** argv, int first) {
  std::string error;
  auto args = Args::Parse(argc, argv, first, {{"json", 0, false}, {"markdown", 0, false}}, &error);
  if (!args || !args->positionals().empty() || (args->Has("json") && args->Has("markdown"))) {
    std::fprintf(stderr, "mcbench metrics: %s\nusage: mcbench metrics [--json | --markdown]\n",
                 !args ? Printable(error).c_str() : args->positionals().empty() ? "give --json or --markdown, not both"
                                                                      : "takes no arguments");
    return kExitBadInput;
  }
  if (args->Has("markdown")) {
    std::fputs(MetricTableMarkdown().c_str(), stdout);
    return kExitOk;
  }
  if (args->Has("json")) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const MetricInfo& m : MetricTable()) {
      nlohmann::ordered_json robots = nlohmann::ordered_json::array();
      if (m.robots & kRailRobot) robots.push_back("rail");
      if (m.robots & kPlanarRobot) robots.push_back("planar");
      nlohmann::ordered_json tolerance = nullptr;
      if (m.better != Better::kInformational)
        tolerance = {{"value", m.tolerance}, {"relative", m.relative}, {"text", ToleranceText(m)}};
      list.push_back({{"name", m.name}, {"kind", KindText(m.kind)}, {"unit", m.unit},
                      {"better", BetterText(m.better)}, {"default_tolerance", tolerance},
                      {"robots", robots}, {"doc", m.doc}});
    }
    std::printf("%s\n", list.dump(2).c_str());
    return kExitOk;
  }
  std::printf("%-21s %-8s %-14s %-9s %-13s %s\n", "NAME", "KIND", "BETTER", "TOLERANCE", "ROBOTS", "UNIT");
  for (const MetricInfo& m : MetricTable())
    std::printf("%-21s %-8s %-14s %-9s %-13s %s\n", std::string(m.name).c_str(), std::string(KindText(m.kind)).c_str(),
                std::string(BetterText(m.better)).c_str(), ToleranceText(m).c_str(), RobotsText(m.robots).c_str(),
                std::string(m.unit).c_str());
  return kExitOk;
}

}  // namespace mcb::cli
