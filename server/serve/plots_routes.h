#pragma once
// The dashboard's read-only API (docs/dashboard-contract.md), registered on a Router; every
// route needs the token when one is configured:
//   GET /v1/examples                      [{"name", "file", "spec"}] from scenarios/jobs/*.json
//   GET /v1/jobs/{id}/plots               {"plots": [{name, title, kind, marks, href}]}
//   GET /v1/jobs/{id}/plots/{name}        one Vega-Lite spec (engine report/result_plots.h)
//   GET /v1/compare?baseline=ID&current=ID  the gate's JSON (gate_report.h) + "plots"
// 404 unknown job or plot, 409 while a job is not finished or has no result, 400 a missing
// parameter, 422 two results the gate cannot compare (it names why).
#include <filesystem>

#include "serve/job_store.h"
#include "serve/router.h"

namespace mcb::serve {

struct PlotsContext {
  JobStore& store;
  std::filesystem::path examples_dir;  // scenarios/jobs
};

void AddPlotsRoutes(Router& router, const PlotsContext& ctx);

// The finished job's result document, or nullopt with the 404/409 error already set on `res`.
std::optional<std::string> FinishedResult(JobStore& store, const std::string& id, httplib::Response& res);

}  // namespace mcb::serve
