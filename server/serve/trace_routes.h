#pragma once
// One trial's trace and its plots, computed on demand, and the lab map image:
//   GET /v1/jobs/{id}/trace?point=P&trial=K[&format=json|csv]
//        the trace `mcbench trace` writes for that point and trial (CSV), or as JSON
//        {"columns", "rows"} (report/trace_plots.h); 400 naming `point`, `trial` or `format`
//   GET /v1/jobs/{id}/trace/plots?point=P&trial=K
//        {"plots": [{name, title, kind, marks, spec}]}: error, nees, path (planar)
//   GET /v1/maps/{name}.png   the lab map in the map frame (map_image.h)
// The job's spec is planned here (cheap, cached; it checks P and K), the trace itself runs in
// a child process (trace_process.h) so that no estimator can crash the service; the last few
// traces are kept in memory, so the page's trace and plot requests run it once.
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "mcb/core/data_root.h"
#include "serve/job_store.h"
#include "serve/map_image.h"
#include "serve/planner.h"
#include "serve/router.h"
#include "serve/serve_options.h"
#include "serve/trace_process.h"

namespace mcb::serve {

struct TraceContext {
  JobStore& store;
  Planner& planner;
  const DataRoot& data;
  const ServeOptions& options;
  MapImages& maps;
};

// The most recent traces by key ("id|point|trial"); thread-safe.
class TraceCache {
 public:
  explicit TraceCache(std::size_t capacity = 8) : capacity_(capacity) {}
  std::optional<std::string> Get(const std::string& key);
  void Put(const std::string& key, std::string csv);

 private:
  std::size_t capacity_;
  std::mutex mutex_;
  std::list<std::pair<std::string, std::string>> entries_;  // most recent first
};

void AddTraceRoutes(Router& router, const TraceContext& ctx, std::shared_ptr<TraceCache> cache);

}  // namespace mcb::serve
