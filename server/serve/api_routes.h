#pragma once
// The /v1 API and /metrics (DESIGN.md "HTTP API"), registered on a Router:
//   POST   /v1/jobs                 202 {id, status, links} + Location; 200 on an
//                                   Idempotency-Key replay; 400 malformed JSON; 413 too large;
//                                   422 invalid spec or key reused with another spec; 429 +
//                                   Retry-After when the queue is full
//   GET    /v1/jobs                 ?status=&page_size= (1-100, default 20)&page_token=
//                                   -> {"jobs": [...], "next_page_token": text | null}, newest first
//   GET    /v1/jobs/{id}            the job (json_codec.h); 404 unknown
//   GET    /v1/jobs/{id}/result     the result document (?format=csv: per-trial CSV); 409 while
//                                   queued or running, or when the job ended without a result
//   POST   /v1/jobs/{id}/cancel     200 with the job once stopped (waits up to 3 s, else 202);
//   DELETE /v1/jobs/{id}            the same; 409 when it had already succeeded or failed
//   GET    /v1/scenarios            {"scenarios": [{name, robot, description, scenario}]}
//   GET    /v1/filters              {"filters": [{robot, type, doc, origin, parameters}]}
//                                   (runner/filter_listing.h: built-ins and loaded plugins)
//   GET    /v1/health               {"status": "ok", ...}
//   GET    /metrics                 Prometheus text (metrics.h)
// With a token configured, /v1/jobs*, /v1/scenarios and /v1/filters need it; /v1/health and /metrics do not.
#include "mcb/core/data_root.h"
#include "mcb/runner/filter_registry.h"
#include "mcb/runner/scenario_catalog.h"
#include "serve/event_log.h"
#include "serve/job_queue.h"
#include "serve/job_store.h"
#include "serve/metrics.h"
#include "serve/planner.h"
#include "serve/router.h"
#include "serve/serve_options.h"

namespace mcb::serve {

struct ApiContext {
  JobStore& store;
  JobQueue& queue;
  Metrics& metrics;
  Planner& planner;
  const ScenarioCatalog& catalog;
  const FilterRegistry& filters;
  const ServeOptions& options;
};

void AddApiRoutes(Router& router, const ApiContext& ctx);

}  // namespace mcb::serve
