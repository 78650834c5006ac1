// `mcbench report RESULT.json [-o report.html]`: a self-contained offline HTML report of a
// result: the summary table with intervals and units and every plot the dashboard shows
// (engine report/), with the vendored Vega scripts from <dir of mcbench>/web/vendor inlined.
// Exit 0 written, 1 cannot write, 2 bad input (unreadable or not a result, no vendor scripts).
#include <cstdio>
#include <filesystem>

#include "cli_args.h"
#include "cli_common.h"
#include "commands.h"
#include "mcb/report/report_html.h"
#include "mcb/report/result_plots.h"

namespace mcb::cli {
namespace {

constexpr const char* kReportUsage = "usage: mcbench report RESULT.json [-o report.html] [--web-dir DIR]\n";

}  // namespace

std::filesystem::path VendorDir(const std::string& web_dir_flag) {
  if (!web_dir_flag.empty()) return std::filesystem::path(web_dir_flag) / "vendor";
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (ec ? std::filesystem::path("web") : exe.parent_path() / "web") / "vendor";
}

int ReportCommand(int argc, char** argv, int first) {
  std::string error;
  auto args = Args::Parse(argc, argv, first, {{"output", 'o'}, {"web-dir"}, {"help", 'h', false}}, &error);
  if (args && args->Has("help")) {
    std::fputs(kReportUsage, stdout);
    return kExitOk;
  }
  if (!args || args->positionals().size() != 1) {
    std::fprintf(stderr, "mcbench report: %s\n%s", !args ? error.c_str() : "expected exactly one RESULT.json",
                 kReportUsage);
    return kExitBadInput;
  }
  const std::string path = args->positionals()[0];
  auto text = ReadFile(path, &error);
  if (!text) {
    std::fprintf(stderr, "mcbench report: %s\n", error.c_str());
    return kExitBadInput;
  }
  auto plots = report::ResultPlots(*text, path);
  auto summary = plots.ok() ? report::ResultSummaryHtml(*text, path) : Expected<std::string>(plots.error());
  if (!summary.ok()) {
    std::fprintf(stderr, "mcbench report: %s\n", Describe(summary.error()).c_str());
    return kExitBadInput;
  }
  auto vendor = report::LoadVendorScripts(VendorDir(args->Get("web-dir")));
  if (!vendor.ok()) {
    std::fprintf(stderr, "mcbench report: %s\n", Describe(vendor.error()).c_str());
    return kExitBadInput;
  }
  const std::string out = args->Get("output", "report.html");
  const std::string html = report::ReportHtml("mcbench report: " + path, *summary, *plots, *vendor);
  if (!WriteFileAtomic(out, html, &error)) {
    std::fprintf(stderr, "mcbench report: %s\n", error.c_str());
    return kExitFailure;
  }
  std::fprintf(stderr, "mcbench report: wrote %s (%zu plots)\n", out.c_str(), plots->size());
  return kExitOk;
}

}  // namespace mcb::cli
