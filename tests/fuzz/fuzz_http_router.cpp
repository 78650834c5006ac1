// A whole HTTP request through the service's router (server/serve/router.h and api_routes.h),
// in-process: the real store (a SQLite file in a temp directory), planner, queue and metrics;
// the queue is not started, so an accepted job stays queued and nothing forks. The input is
//   METHOD TARGET\n(Name: value\n)*\nBODY
// A handler that throws, or any answer 500, is a finding (the service turns both into 500s).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "fuzz_target.h"
#include "mcb/runner/filter_registry.h"
#include "serve/api_routes.h"
#include "serve/trial_writer.h"

namespace {

using namespace mcb;
using namespace mcb::serve;

struct Fixture {
  std::filesystem::path dir;
  ServeOptions options;
  std::unique_ptr<DataRoot> data;
  std::unique_ptr<ScenarioCatalog> catalog;
  FilterRegistry filters = FilterRegistry::BuiltIn();
  EventLog log{nullptr};
  Metrics metrics;
  std::unique_ptr<JobStore> store;
  std::unique_ptr<Planner> planner;
  std::unique_ptr<TrialWriter> writer;
  std::unique_ptr<JobQueue> queue;
  std::unique_ptr<Router> router;
};

Fixture& Shared() {
  static Fixture* f = [] {
    auto* fx = new Fixture;
    fx->dir = std::filesystem::temp_directory_path() / ("mcb_fuzz_router_" + std::to_string(::getpid()));
    std::filesystem::create_directories(fx->dir);
    fx->options.db_path = (fx->dir / "jobs.db").string();
    fx->options.token = "fuzz-token";
    fx->options.limits.max_points = 50;
    auto root = DataRoot::Find("");
    auto catalog = ScenarioCatalog::Load(ScenarioCatalog::DefaultDir());
    std::string error;
    fx->store = JobStore::Open(fx->options.db_path, &error);
    if (!root.ok() || !catalog.ok() || !fx->store) {
      std::fprintf(stderr, "fuzz_http_router: setup failed: %s\n", error.c_str());
      std::abort();
    }
    fx->data = std::make_unique<DataRoot>(*root);
    fx->catalog = std::make_unique<ScenarioCatalog>(*catalog);
    fx->planner = std::make_unique<Planner>(*fx->data, *fx->catalog, fx->options.limits, &fx->filters);
    fx->writer = std::make_unique<TrialWriter>(*fx->store, fx->log);
    QueueOptions q;
    q.max_queue = 8;
    fx->queue = std::make_unique<JobQueue>(*fx->store, *fx->writer, fx->log, fx->metrics, *fx->planner, q);
    fx->router = std::make_unique<Router>(fx->options.token);
    AddApiRoutes(*fx->router, ApiContext{*fx->store, *fx->queue, fx->metrics, *fx->planner,
                                         *fx->catalog, fx->filters, fx->options});
    std::atexit([] { std::filesystem::remove_all(Shared().dir); });
    return fx;
  }();
  return *f;
}

// "GET /v1/jobs?x=1\nAuthorization: Bearer t\n\nbody" -> a request as cpp-httplib parses one.
httplib::Request ToRequest(std::string_view text) {
  httplib::Request req;
  std::size_t eol = text.find('\n');
  const std::string_view first = text.substr(0, eol);
  const std::size_t sp = first.find(' ');
  req.method = std::string(first.substr(0, sp));
  std::string target = sp == std::string_view::npos ? "/" : std::string(first.substr(sp + 1));
  if (const auto q = target.find('?'); q != std::string::npos) {
    httplib::detail::parse_query_text(target.substr(q + 1), req.params);
    target.resize(q);
  }
  req.path = httplib::detail::decode_url(target, false);
  std::size_t pos = eol == std::string_view::npos ? text.size() : eol + 1;
  while (pos < text.size()) {
    eol = text.find('\n', pos);
    const std::string_view line = text.substr(pos, eol == std::string_view::npos ? std::string_view::npos : eol - pos);
    pos = eol == std::string_view::npos ? text.size() : eol + 1;
    if (line.empty()) break;
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) continue;
    std::string_view value = line.substr(colon + 1);
    while (!value.empty() && value.front() == ' ') value.remove_prefix(1);
    req.headers.emplace(std::string(line.substr(0, colon)), std::string(value));
  }
  req.body = std::string(text.substr(pos));
  return req;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (256 << 10)) return 0;  // the server refuses bodies over its limit before routing
  Fixture& f = Shared();
  const httplib::Request req = ToRequest(mcb::fuzz::AsText(data, size));
  httplib::Response res;
  try {
    f.router->Dispatch(req, res);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "handler threw: %s\n", e.what());
    mcb::fuzz::Finding();
  }
  if (res.status == 500) {
    std::fprintf(stderr, "500: %s\n", res.body.c_str());
    mcb::fuzz::Finding();
  }
  return 0;
}
