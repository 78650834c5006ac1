// Composition of the service and the cpp-httplib hooks: payload limit (413), error bodies for
// responses httplib makes itself, the exception handler (500, logged; the server keeps going)
// and the request log.
#include "serve/service.h"

#include <chrono>
#include <cstdlib>
#include <exception>

#include "serve/api_routes.h"
#include "serve/json_codec.h"
#include "serve/plots_routes.h"
#include "serve/static_routes.h"
#include "serve/trace_routes.h"

namespace mcb::serve {
namespace {

std::string CodeForStatus(int status) {
  switch (status) {
    case 400: return "bad_request";
    case 404: return "not_found";
    case 405: return "method_not_allowed";
    case 413: return "too_large";
    case 414: return "uri_too_long";
    default: return status >= 500 ? "internal" : "http_" + std::to_string(status);
  }
}

}  // namespace

Service::Service(const ServeOptions& options, DataRoot data, ScenarioCatalog catalog,
                 std::FILE* log, std::unique_ptr<JobStore> store, FilterRegistry filters)
    : options_(options), data_(std::move(data)), catalog_(std::move(catalog)),
      filters_(std::move(filters)), log_(log), store_(std::move(store)),
      planner_(data_, catalog_, options.limits, &filters_), router_(options.token) {
  writer_ = std::make_unique<TrialWriter>(*store_, log_);
  QueueOptions q;
  q.workers = options_.workers;
  q.max_queue = options_.max_queue;
  q.threads = options_.threads;
  q.worker.executable = options_.worker_executable;
  q.worker.db_path = options_.db_path;
  q.worker.data_root = data_.dir().string();
  q.worker.extra_args = options_.worker_args;
  for (const std::string& dir : options_.plugin_dirs) {
    q.worker.extra_args.push_back("--plugin-dir");
    q.worker.extra_args.push_back(dir);
  }
  q.worker.memory_limit_bytes = options_.job_memory_limit_bytes;
  q.job_timeout = std::chrono::seconds(options_.job_timeout_s);
  queue_ = std::make_unique<JobQueue>(*store_, *writer_, log_, metrics_, planner_, q);
}

std::unique_ptr<Service> Service::Create(const ServeOptions& options, DataRoot data,
                                         ScenarioCatalog catalog, std::FILE* log,
                                         std::string* error, FilterRegistry filters) {
  auto store = JobStore::Open(options.db_path, error);
  if (!store) return nullptr;
  std::unique_ptr<Service> s(
      new Service(options, std::move(data), std::move(catalog), log, std::move(store),
                  std::move(filters)));
  s->ConfigureServer();
  s->queue_->Start();
  return s;
}

Service::~Service() { Stop(); }

void Service::ConfigureServer() {
  AddApiRoutes(router_, ApiContext{*store_, *queue_, metrics_, planner_, catalog_, filters_, options_});
  AddPlotsRoutes(router_, PlotsContext{*store_, ScenarioCatalog::DefaultDir() / "jobs"});
  const std::filesystem::path web_dir =
      options_.web_dir.empty() ? DefaultWebDir() : std::filesystem::path(options_.web_dir);
  if (!std::filesystem::is_regular_file(web_dir / "index.html"))
    log_.Write("web_dir_missing", {{"path", (web_dir / "index.html").string()},
                                   {"fix", "cmake --build build/release --target mcbench, or --web-dir DIR"}});
  AddStaticRoutes(router_, web_dir);
  maps_ = std::make_unique<MapImages>(data_);
  AddTraceRoutes(router_, TraceContext{*store_, planner_, data_, options_, *maps_},
                 std::make_shared<TraceCache>());
  router_.Install(server_);
  server_.set_payload_max_length(options_.max_body_bytes);
  server_.set_keep_alive_timeout(2);
  server_.set_error_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;  // a handler already wrote an error body
    std::string message = "HTTP " + std::to_string(res.status) + " for " + req.method + " " + req.path;
    if (res.status == 413) message = "request body is larger than the server's limit";
    if (res.status == 400 && req.body.empty() && !req.has_header("Content-Length")) {
      // cpp-httplib refuses a POST/PUT/PATCH without a length before any route sees it: a
      // method the path does not allow is still a 405, a missing body is named as such.
      const std::string allow = router_.AllowedMethods(req.path);
      if (!allow.empty() && (", " + allow + ",").find(", " + req.method + ",") == std::string::npos) {
        res.status = 405;
        res.set_header("Allow", allow);
        message = req.method + " is not allowed on " + req.path + "; allowed: " + allow;
      } else {
        message = req.method + " " + req.path +
                  " needs a body with a Content-Length (or chunked Transfer-Encoding)";
      }
    }
    SetError(res, res.status, CodeForStatus(res.status), message);
  });
  server_.set_exception_handler(
      [this](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
        std::string what = "unknown exception";
        try {
          if (ep) std::rethrow_exception(ep);
        } catch (const std::exception& e) {
          what = e.what();
        } catch (...) {
        }
        log_.Write("exception", {{"method", req.method}, {"path", req.path}, {"message", what}});
        SetError(res, 500, "internal", "internal error while serving " + req.method + " " +
                                           req.path + " (logged)");
      });
  server_.set_logger([this](const httplib::Request& req, const httplib::Response& res) {
    LogRequest(req, res);
  });
}

void Service::LogRequest(const httplib::Request& req, const httplib::Response& res) {
  nlohmann::ordered_json ms = nullptr;
  double seconds = 0.0;
  const std::string timing = res.get_header_value("Server-Timing");
  if (auto pos = timing.find("dur="); pos != std::string::npos) {
    const double v = std::strtod(timing.c_str() + pos + 4, nullptr);
    ms = v;
    seconds = v / 1000.0;
  }
  metrics_.ObserveRequest(req.method, router_.PatternOf(req.path), res.status, seconds);
  log_.Write("request",
             {{"method", req.method}, {"path", req.path}, {"status", res.status}, {"ms", ms}});
}

int Service::Bind(std::string* error) {
  if (options_.port == 0) {
    port_ = server_.bind_to_any_port(options_.host);
  } else {
    port_ = server_.bind_to_port(options_.host, options_.port) ? options_.port : -1;
  }
  if (port_ <= 0) {
    *error = "cannot listen on " + options_.host + ":" + std::to_string(options_.port);
    port_ = 0;
  }
  return port_;
}

void Service::Run() { server_.listen_after_bind(); }

void Service::RunInBackground() {
  background_ = std::thread([this] { Run(); });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (port_ > 0 && !server_.is_running() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

void Service::Stop() {
  std::lock_guard lock(stop_mutex_);
  if (stopped_) return;
  stopped_ = true;
  server_.stop();
  if (background_.joinable()) background_.join();
  queue_->Shutdown();
  writer_->Flush();
  log_.Write("stopped", nlohmann::ordered_json::object());
}

}  // namespace mcb::serve
