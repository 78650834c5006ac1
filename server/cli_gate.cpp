// `mcbench gate --baseline B.json --current C.json [--tolerance METRIC=5%]... [--gate-file G.json]
//  [--json verdicts.json] [--junit junit.xml] [--html gate.html] [--strict] [--fail-on-timing]`:
// compares two results
// (engine/include/mcb/gate/gate.h); Markdown report on stdout; --html: the same verdicts and
// the paired plot as a self-contained offline page (report/report_html.h). Exit 0 pass, 1 regression, 2 bad
// input (missing or unreadable file, not a result, mismatched specs, bad tolerance).
#include <cstdio>
#include <string>
#include <vector>

#include "cli_args.h"
#include "cli_common.h"
#include "commands.h"
#include "mcb/gate/gate.h"
#include "mcb/gate/gate_report.h"
#include "mcb/report/compare_plots.h"
#include "mcb/report/report_html.h"
#include "mcb/runner/result_json.h"

namespace mcb::cli {
namespace {

constexpr const char* kGateUsage =
    "usage: mcbench gate --baseline B.json --current C.json [--tolerance METRIC=5%|METRIC=0.002]...\n"
    "                    [--gate-file gate.json] [--json verdicts.json] [--junit junit.xml]\n"
    "                    [--html gate.html [--web-dir DIR]] [--strict] [--fail-on-timing]\n";

int BadInput(const std::string& message) {
  std::fprintf(stderr, "mcbench gate: %s\n", message.c_str());
  return kExitBadInput;
}

std::optional<JobResult> LoadResult(const std::string& path, std::string* error) {
  auto text = ReadFile(path, error);
  if (!text) return std::nullopt;
  auto r = ResultFromJson(*text, path);
  if (!r.ok()) {
    *error = Describe(r.error());
    return std::nullopt;
  }
  return std::move(*r);
}

}  // namespace

int GateCommand(int argc, char** argv, int first) {
  // --tolerance may repeat: collect every occurrence, pass the rest to Args.
  std::vector<std::string> tolerances;
  std::vector<char*> rest(argv, argv + first);
  for (int i = first; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--tolerance") {
      if (i + 1 >= argc) return BadInput("option '--tolerance' needs a value\n" + std::string(kGateUsage));
      tolerances.push_back(argv[++i]);
    } else if (a.rfind("--tolerance=", 0) == 0) {
      tolerances.push_back(a.substr(12));
    } else {
      rest.push_back(argv[i]);
    }
  }
  std::string error;
  auto args = Args::Parse(static_cast<int>(rest.size()), rest.data(), first,
                          {{"baseline"}, {"current"}, {"gate-file"}, {"json"}, {"junit"}, {"html"}, {"web-dir"},
                           {"strict", 0, false}, {"fail-on-timing", 0, false}, {"help", 'h', false}},
                          &error);
  if (!args) return BadInput(error + "\n" + kGateUsage);
  if (args->Has("help")) {
    std::fputs(kGateUsage, stdout);
    return kExitOk;
  }
  if (!args->positionals().empty()) return BadInput("unexpected argument '" + args->positionals()[0] + "'\n" + kGateUsage);
  if (!args->Has("baseline") || !args->Has("current"))
    return BadInput("--baseline and --current are required\n" + std::string(kGateUsage));

  gate::CompareOptions options;
  options.strict = args->Has("strict");
  if (args->Has("gate-file")) {
    auto text = ReadFile(args->Get("gate-file"), &error);
    if (!text) return BadInput(error);
    if (auto err = gate::ApplyGateFile(*text, args->Get("gate-file"), &options.gate)) return BadInput(Describe(*err));
  }
  for (const auto& t : tolerances)
    if (auto err = gate::ApplyToleranceOption(t, &options.gate)) return BadInput(Describe(*err));
  if (args->Has("fail-on-timing")) options.gate.fail_on_timing = true;

  std::optional<report::VendorScripts> vendor;
  if (args->Has("html")) {  // before any work: a missing vendor dir is bad input
    auto v = report::LoadVendorScripts(VendorDir(args->Get("web-dir")));
    if (!v.ok()) return BadInput(Describe(v.error()));
    vendor = std::move(*v);
  }
  auto baseline = LoadResult(args->Get("baseline"), &error);
  if (!baseline) return BadInput("baseline: " + error);
  auto current = LoadResult(args->Get("current"), &error);
  if (!current) return BadInput("current: " + error);
  auto report = gate::Compare(*baseline, *current, options);
  if (!report.ok()) return BadInput(Describe(report.error()));
  report->baseline_name = args->Get("baseline");
  report->current_name = args->Get("current");

  std::fputs(gate::GateMarkdown(*report).c_str(), stdout);
  if (args->Has("json") && !WriteFileAtomic(args->Get("json"), gate::GateJson(*report), &error)) {
    std::fprintf(stderr, "mcbench gate: %s\n", error.c_str());
    return kExitFailure;
  }
  if (args->Has("junit") && !WriteFileAtomic(args->Get("junit"), gate::GateJunit(*report), &error)) {
    std::fprintf(stderr, "mcbench gate: %s\n", error.c_str());
    return kExitFailure;
  }
  if (vendor) {
    const std::string html =
        report::ReportHtml("mcbench gate: " + report->current_name + " against " + report->baseline_name,
                           report::GateSummaryHtml(*report), report::ComparePlots(*report), *vendor);
    if (!WriteFileAtomic(args->Get("html"), html, &error)) {
      std::fprintf(stderr, "mcbench gate: %s\n", error.c_str());
      return kExitFailure;
    }
  }
  if (report->failed)
    std::fprintf(stderr, "mcbench gate: regression: %d accuracy row(s) failed%s\n", report->regressions,
                 report->timing_regressions > 0 && options.gate.fail_on_timing ? " (timing included)" : "");
  return report->ExitCode();
}

}  // namespace mcb::cli
