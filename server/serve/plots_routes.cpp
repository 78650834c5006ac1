#include "serve/plots_routes.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "mcb/core/file_read.h"
#include "mcb/gate/gate.h"
#include "mcb/gate/gate_report.h"
#include "mcb/report/compare_plots.h"
#include "mcb/report/result_plots.h"
#include "mcb/runner/result_json.h"

namespace mcb::serve {
namespace {

using httplib::Request;
using httplib::Response;
using nlohmann::ordered_json;
using Captures = std::vector<std::string>;

std::string Dump(const ordered_json& j) {
  return j.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
}

ordered_json Examples(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ordered_json list = ordered_json::array();
  for (const auto& f : files) {
    const auto text = ReadFileBytes(f, f.filename().string());
    if (!text.ok()) continue;  // as an unparsable one: a test of the bundled files reads them all
    ordered_json spec = ordered_json::parse(*text, nullptr, false);
    if (spec.is_discarded()) continue;  // a test of the bundled files checks they parse
    list.push_back({{"name", f.stem().string()}, {"file", f.filename().string()}, {"spec", spec}});
  }
  return list;
}

std::optional<std::vector<report::Plot>> JobPlots(const PlotsContext& ctx, const std::string& id,
                                                  Response& res) {
  auto result = FinishedResult(ctx.store, id, res);
  if (!result) return std::nullopt;
  auto plots = report::ResultPlots(*result, "job " + id);
  if (!plots.ok()) {
    SetError(res, 500, "internal", "cannot plot the result of job " + id + ": " + Describe(plots.error()));
    return std::nullopt;
  }
  return std::move(*plots);
}

void Compare(const PlotsContext& ctx, const Request& req, Response& res) {
  for (const char* p : {"baseline", "current"})
    if (!req.has_param(p) || req.get_param_value(p).empty())
      return SetError(res, 400, "invalid_parameter", std::string("the query parameter ") + p +
                                                         " (a job id) is required", p);
  const std::string b = req.get_param_value("baseline"), c = req.get_param_value("current");
  auto bt = FinishedResult(ctx.store, b, res);
  if (!bt) return;
  auto ct = FinishedResult(ctx.store, c, res);
  if (!ct) return;
  auto baseline = ResultFromJson(*bt, "job " + b);
  auto current = ResultFromJson(*ct, "job " + c);
  if (!baseline.ok() || !current.ok())
    return SetError(res, 500, "internal", "a stored result cannot be read back");
  auto report = gate::Compare(*baseline, *current, gate::CompareOptions{});
  if (!report.ok())
    return SetError(res, 422, "not_comparable", Describe(report.error()));
  report->baseline_name = "job " + b;
  report->current_name = "job " + c;
  ordered_json doc = ordered_json::parse(gate::GateJson(*report));
  doc["baseline"] = b;
  doc["current"] = c;
  doc["plots"] = ordered_json::parse(report::PlotsWithSpecsJson(report::ComparePlots(*report)))["plots"];
  SetJson(res, 200, Dump(doc));
}

}  // namespace

std::optional<std::string> FinishedResult(JobStore& store, const std::string& id, Response& res) {
  auto job = store.Get(id);
  if (!job) {
    SetError(res, 404, "not_found", "no job with id \"" + id + "\"");
    return std::nullopt;
  }
  if (!IsFinished(job->status)) {
    SetError(res, 409, "not_finished",
             "job " + id + " is " + std::string(StatusName(job->status)) +
                 "; its plots are available once it has finished");
    return std::nullopt;
  }
  auto text = job->has_result ? store.ResultJson(id) : std::nullopt;
  if (!text) {
    SetError(res, 409, "no_result",
             "job " + id + " is " + std::string(StatusName(job->status)) + " without a result" +
                 (job->error ? ": " + *job->error : std::string()));
    return std::nullopt;
  }
  return text;
}

void AddPlotsRoutes(Router& router, const PlotsContext& ctx) {
  router.Add("GET", "/v1/examples", true, [ctx](const Request&, Response& res, const Captures&) {
    SetJson(res, 200, Dump(Examples(ctx.examples_dir)));
  });
  router.Add("GET", "/v1/jobs/{id}/plots", true, [ctx](const Request&, Response& res, const Captures& c) {
    auto plots = JobPlots(ctx, c[0], res);
    if (plots) SetJson(res, 200, report::PlotIndexJson(*plots, "/v1/jobs/" + c[0] + "/plots/"));
  });
  router.Add("GET", "/v1/jobs/{id}/plots/{name}", true,
             [ctx](const Request&, Response& res, const Captures& c) {
               auto plots = JobPlots(ctx, c[0], res);
               if (!plots) return;
               const report::Plot* p = report::FindPlot(*plots, c[1]);
               if (p == nullptr)
                 return SetError(res, 404, "not_found",
                                 "job " + c[0] + " has no plot \"" + c[1] + "\"; GET /v1/jobs/" + c[0] +
                                     "/plots lists them", "name");
               SetJson(res, 200, p->spec_json);
             });
  router.Add("GET", "/v1/compare", true,
             [ctx](const Request& req, Response& res, const Captures&) { Compare(ctx, req, res); });
}

}  // namespace mcb::serve
