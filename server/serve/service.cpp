// Composition of the service and the cpp-httplib hooks: payload limit (413), error bodies for
// responses httplib makes itself, the exception handler (500, logged; the server keeps going)
// and the request log.
#include "serve/service.h"

#include <algorithm>
#include <chrono>
#include <iterator>
#include <string_view>
#include <cstdlib>
#include <exception>
#include <filesystem>

#include "serve/api_routes.h"
#include "serve/json_codec.h"
#include "serve/slurm_executor.h"
#include "slurm/command_runner.h"
#include "serve/plots_routes.h"
#include "serve/static_routes.h"
#include "serve/trace_routes.h"

namespace mcb::serve {
namespace {

FrontOptions FrontOptionsOf(const ServeOptions& o) {
  FrontOptions f;
  f.request_timeout = std::chrono::milliseconds(o.request_timeout_ms);
  f.keep_alive_timeout = std::chrono::milliseconds(o.keep_alive_timeout_ms);
  f.limits.max_total = o.max_connections;
  f.limits.max_per_client = o.max_connections_per_client;
  return f;
}

// What an overflow connection (http_front.h) may ask: enough to see that the service lives.
bool AnsweredOnOverflow(const std::string& path) {
  return path == "/v1/health" || path == "/metrics";
}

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
                 std::FILE* log, std::unique_ptr<StoreLock> lock, std::unique_ptr<JobStore> store,
                 FilterRegistry filters)
    : lock_(std::move(lock)), options_(options), data_(std::move(data)), catalog_(std::move(catalog)),
      filters_(std::move(filters)), log_(log), store_(std::move(store)),
      planner_(data_, catalog_, options.limits, &filters_), router_(options.token),
      server_(FrontOptionsOf(options)) {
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
  if (options_.executor == "slurm") q.executor = slurm_executor_ = MakeSlurmExecutor();
  queue_ = std::make_unique<JobQueue>(*store_, *writer_, log_, metrics_, planner_, q);
  retention_ = std::make_unique<Retention>(
      *store_, log_,
      RetentionPolicy{options_.retain_days, options_.max_jobs,
                      std::chrono::milliseconds(options_.retention_interval_ms)});
}

std::shared_ptr<Executor> Service::MakeSlurmExecutor() {
  namespace fs = std::filesystem;
  std::error_code ec;
  SlurmExecutorOptions s;
  s.shards = options_.slurm_shards;
  s.trials_per_shard = options_.slurm_trials_per_shard;
  s.work_dir = options_.slurm_work_dir.empty()
                   ? (fs::absolute(options_.db_path, ec).parent_path() / "slurm").string()
                   : fs::absolute(options_.slurm_work_dir, ec).string();
  s.max_attempts = options_.slurm_max_attempts;
  s.poll = std::chrono::milliseconds(options_.slurm_poll_ms);
  s.script.mcbench = options_.worker_executable == "/proc/self/exe"
                         ? fs::read_symlink("/proc/self/exe", ec).string()
                         : fs::absolute(options_.worker_executable, ec).string();
  s.script.data_root = fs::absolute(data_.dir(), ec).string();
  for (const std::string& d : options_.plugin_dirs) s.script.plugin_dirs.push_back(fs::absolute(d, ec).string());
  s.script.partition = options_.slurm_partition;
  s.script.time_limit = options_.slurm_time;
  s.script.cpus_per_task = options_.slurm_cpus_per_task;
  std::string error;
  auto store = SlurmStore::Open(options_.db_path, &error);
  if (!store) {
    log_.Write("slurm_store_error", {{"message", error}});
    return nullptr;
  }
  return std::make_shared<SlurmExecutor>(std::move(s), std::move(store), planner_, log_);
}

std::unique_ptr<Service> Service::Create(const ServeOptions& options, DataRoot data,
                                         ScenarioCatalog catalog, std::FILE* log,
                                         std::string* error, FilterRegistry filters) {
  if (options.executor == "slurm") {  // fail at start, not at the first job
    const std::vector<std::string> probe = {"sbatch", "--version"};
    const slurm::CommandOutput r = slurm::RunProgram(probe);
    if (!r.ok()) {
      *error = "--executor slurm: " + r.Describe(probe);
      return nullptr;
    }
  }
  auto lock = StoreLock::Acquire(options.db_path, error);
  if (!lock) return nullptr;
  auto store = JobStore::Open(options.db_path, error, /*check_integrity=*/true);
  if (!store) return nullptr;
  std::unique_ptr<Service> s(
      new Service(options, std::move(data), std::move(catalog), log, std::move(lock),
                  std::move(store), std::move(filters)));
  if (options.executor == "slurm" && !s->slurm_executor_) {
    *error = "--executor slurm: cannot open a second connection to " + options.db_path;
    return nullptr;
  }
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
  AddTraceRoutes(router_, TraceContext{*store_, planner_, filters_, data_, options_, *maps_},
                 std::make_shared<TraceCache>());
  router_.Install(server_);
  metrics_.AddSection([this] {
    const ConnectionCounts c = server_.Counts();
    auto metric = [](const char* name, const char* type, const char* help, std::uint64_t v) {
      return std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " " + type + "\n" +
             name + " " + std::to_string(v) + "\n";
    };
    return metric("mcbench_http_connections", "gauge", "Open HTTP connections.", c.open) +
           metric("mcbench_http_connections_evicted_total", "counter",
                  "Idle connections closed to make room under the connection limits.",
                  c.evicted_total) +
           metric("mcbench_http_connections_overflow_total", "counter",
                  "Connections past the limits served health and metrics only.",
                  c.overflow_total) +
           metric("mcbench_http_connections_refused_total", "counter",
                  "Connections refused with 503 at once.", c.refused_total) +
           metric("mcbench_http_request_timeouts_total", "counter",
                  "Requests closed with 408: not received within the request timeout.",
                  server_.request_timeouts());
  });
  server_.set_payload_max_length(options_.max_body_bytes);
  server_.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (!req.has_header(HttpFront::kOverflowHeader) || AnsweredOnOverflow(req.path))
      return httplib::Server::HandlerResponse::Unhandled;
    res.set_header("Retry-After", "1");
    SetError(res, 503, "too_many_connections",
             "too many connections are open (at most " + std::to_string(options_.max_connections) +
                 ", " + std::to_string(options_.max_connections_per_client) +
                 " per client, none idle); only /v1/health and /metrics answer now; retry later");
    return httplib::Server::HandlerResponse::Handled;
  });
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
  server_.SetRequestLogger([this](const httplib::Request& req, const httplib::Response& res) {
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
  // Label values must stay few: cpp-httplib logs a request it refused (400) with whatever
  // method the client wrote, and fuzzed methods grew the metric maps without bound.
  static constexpr std::string_view kMethods[] = {"GET",    "HEAD",    "POST",  "PUT",
                                                  "DELETE", "OPTIONS", "PATCH"};
  const bool known = std::find(std::begin(kMethods), std::end(kMethods), req.method) != std::end(kMethods);
  metrics_.ObserveRequest(known ? req.method : "other", router_.PatternOf(req.path), res.status,
                          seconds);
  log_.Write("request",
             {{"method", req.method}, {"path", req.path}, {"status", res.status}, {"ms", ms}});
}

int Service::Bind(std::string* error) {
  port_ = server_.Bind(options_.host, options_.port, error);
  return port_;
}

void Service::Run() { server_.Serve(); }

void Service::RunInBackground() {
  background_ = std::thread([this] { Run(); });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (port_ > 0 && !server_.serving() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

void Service::Stop() {
  std::lock_guard lock(stop_mutex_);
  if (stopped_) return;
  stopped_ = true;
  server_.Shutdown();
  if (background_.joinable()) background_.join();
  queue_->Shutdown();
  retention_.reset();
  writer_->Flush();
  log_.Write("stopped", nlohmann::ordered_json::object());
}

}  // namespace mcb::serve
