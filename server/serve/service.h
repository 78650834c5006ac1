#pragma once
// The whole HTTP service, composed: store (SQLite), trial writer, job queue and workers,
// metrics, routes, and the cpp-httplib server with its request log, error bodies and exception
// handler. `mcbench serve` runs one; tests run one in-process on a free port.
//
//   auto service = Service::Create(options, data, catalog, stderr, &error);
//   int port = service->Bind(&error);   // 0 when binding fails
//   service->Run();                     // blocks until Stop() (from another thread)
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include <httplib.h>

#include "mcb/core/data_root.h"
#include "mcb/runner/scenario_catalog.h"
#include "serve/event_log.h"
#include "serve/job_queue.h"
#include "serve/job_store.h"
#include "serve/map_image.h"
#include "serve/metrics.h"
#include "mcb/runner/filter_registry.h"
#include "serve/planner.h"
#include "serve/router.h"
#include "serve/serve_options.h"
#include "serve/trial_writer.h"

namespace mcb::serve {

class Service {
 public:
  // Opens the store and recovers unfinished jobs (they start running at once). nullptr with
  // *error set when the database cannot be opened or migrated. `log` may be null.
  // `filters`: the built-in filters plus the plugins loaded from options.plugin_dirs (the
  // caller loads them; each worker process loads the same directories again).
  static std::unique_ptr<Service> Create(const ServeOptions& options, DataRoot data,
                                         ScenarioCatalog catalog, std::FILE* log,
                                         std::string* error,
                                         FilterRegistry filters = FilterRegistry::BuiltIn());
  ~Service();  // Stop()
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  // Binds options.host:options.port (port 0: any free port). Returns the port, or 0 with *error.
  int Bind(std::string* error);
  // Serves until Stop(). Call after Bind().
  void Run();
  // Run() on a background thread (tests).
  void RunInBackground();
  // Stops accepting, finishes in-flight requests, checkpoints running jobs (they stay
  // `running` in the store and resume on the next start) and writes every pending trial.
  // Idempotent; safe from any thread except a request handler.
  void Stop();

  const std::string& host() const { return options_.host; }
  int port() const { return port_; }

 private:
  Service(const ServeOptions& options, DataRoot data, ScenarioCatalog catalog, std::FILE* log,
          std::unique_ptr<JobStore> store, FilterRegistry filters);
  void ConfigureServer();
  void LogRequest(const httplib::Request& req, const httplib::Response& res);

  ServeOptions options_;
  DataRoot data_;
  ScenarioCatalog catalog_;
  FilterRegistry filters_;
  EventLog log_;
  Metrics metrics_;
  std::unique_ptr<JobStore> store_;
  Planner planner_;
  std::unique_ptr<TrialWriter> writer_;
  std::unique_ptr<JobQueue> queue_;
  std::unique_ptr<MapImages> maps_;
  Router router_;
  httplib::Server server_;
  int port_ = 0;
  std::thread background_;
  std::mutex stop_mutex_;
  bool stopped_ = false;
};

}  // namespace mcb::serve
