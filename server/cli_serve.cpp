// `mcbench serve`: the HTTP service (server/serve/). Prints `listening on http://HOST:PORT` on
// stdout once bound, logs JSON lines on stderr, and on SIGTERM/SIGINT stops accepting,
// stops the running jobs' worker processes (their trials stay; the jobs resume on the next
// start) and exits 0.
#include <pthread.h>
#include <signal.h>

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <type_traits>

#include "cli_args.h"
#include "cli_common.h"
#include "commands.h"
#include "serve/service.h"

namespace mcb::cli {
namespace {

constexpr const char* kServeUsage =
    "usage: mcbench serve [--data ROOT] [--host 127.0.0.1] [--port 8080] [--db var/mcbench.db]\n"
    "                     [--token T] [--workers 1] [--max-queue 64] [--max-body-bytes 1048576]\n"
    "                     [--threads 0] [--max-trials 100000] [--max-points 1000]\n"
    "                     [--max-total-trials 1000000] [--max-threads 256]\n"
    "                     [--job-timeout 0] [--job-memory-limit BYTES] [--plugin-dir DIR]...\n"
    "  --port 0 picks a free port; --token (or $MCBENCH_TOKEN) requires\n"
    "  \"Authorization: Bearer T\" on /v1/jobs* and /v1/scenarios; --threads 0 uses every core\n"
    "  Each job runs in its own worker process; a worker that crashes fails its job only.\n"
    "  --job-timeout SECONDS   a job running longer is killed and failed (0: no timeout)\n"
    "  --job-memory-limit N    address-space limit of each worker (RLIMIT_AS), bytes or with a\n"
    "                          suffix K, M, G (1024-based), e.g. 512M, 2G (default: none)\n"
    "  --plugin-dir DIR        load estimator plugins (*.so) from DIR (repeatable; also\n"
    "                          $MCBENCH_PLUGIN_PATH); GET /v1/filters lists every estimator\n"
    "  --web-dir DIR           the dashboard's files (default: web/ beside the mcbench binary)\n"
    "  --trace-timeout SECONDS a trace (GET /v1/jobs/{id}/trace) running longer is stopped (120)\n";

// "512M" -> 536870912. Suffixes K, M, G, T (1024-based, optional trailing B or iB).
std::optional<std::uint64_t> ParseByteSize(const std::string& text) {
  std::size_t i = 0;
  while (i < text.size() && text[i] >= '0' && text[i] <= '9') ++i;
  if (i == 0 || i > 15) return std::nullopt;
  std::uint64_t value = std::stoull(text.substr(0, i));
  std::string suffix = text.substr(i);
  for (char& c : suffix) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (suffix.size() > 1 && (suffix.ends_with("IB") || suffix.ends_with("B")))
    suffix.erase(suffix.size() - (suffix.ends_with("IB") ? 2 : 1));
  int shift = 0;
  if (suffix == "K") shift = 10;
  else if (suffix == "M") shift = 20;
  else if (suffix == "G") shift = 30;
  else if (suffix == "T") shift = 40;
  else if (!suffix.empty() && suffix != "B") return std::nullopt;
  if (shift > 0 && value > (std::uint64_t{1} << (63 - shift))) return std::nullopt;
  return value << shift;
}

}  // namespace

int ServeCommand(int argc, char** argv, int first) {
  for (int i = first; i < argc; ++i) {
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      std::fputs(kServeUsage, stdout);
      return kExitOk;
    }
  }
  std::string error;
  auto args = Args::Parse(argc, argv, first,
                          {{"data"}, {"host"}, {"port"}, {"db"}, {"token"}, {"workers"},
                           {"max-queue"}, {"max-body-bytes"}, {"threads"}, {"max-trials"},
                           {"max-points"}, {"max-total-trials"}, {"max-threads"},
                           {"job-timeout"}, {"job-memory-limit"}, {kPluginDirOption},
                           {"web-dir"}, {"trace-timeout"}},
                          &error);
  if (!args || !args->positionals().empty()) {
    std::fprintf(stderr, "mcbench serve: %s\n%s", args ? "takes no positional arguments" : error.c_str(),
                 kServeUsage);
    return kExitBadInput;
  }
  serve::ServeOptions o;
  o.host = args->Get("host", o.host);
  o.db_path = args->Get("db", o.db_path);
  o.token = args->Get("token");
  if (o.token.empty())
    if (const char* env = std::getenv("MCBENCH_TOKEN")) o.token = env;
  bool ok = true;
  auto int_option = [&](const char* name, long long min, long long max, auto* out) {
    if (!ok || !args->Has(name)) return;
    auto v = ParseIntOption(name, args->Get(name), min, max, &error);
    if (!v) {
      ok = false;
      return;
    }
    *out = static_cast<std::remove_pointer_t<decltype(out)>>(*v);
  };
  int_option("port", 0, 65535, &o.port);
  int_option("workers", 1, 64, &o.workers);
  int_option("max-queue", 1, 100000, &o.max_queue);
  int_option("max-body-bytes", 1024, 1LL << 30, &o.max_body_bytes);
  int_option("threads", 0, 1024, &o.threads);
  int_option("max-trials", 1, 100'000'000, &o.limits.max_trials);
  int_option("max-points", 1, 10'000'000, &o.limits.max_points);
  int_option("max-total-trials", 1, 1'000'000'000, &o.limits.max_total_trials);
  int_option("max-threads", 1, 1024, &o.limits.max_threads);
  int_option("job-timeout", 0, 365LL * 24 * 3600, &o.job_timeout_s);
  int_option("trace-timeout", 1, 24LL * 3600, &o.trace_timeout_s);
  o.web_dir = args->Get("web-dir");
  o.limits.max_spec_bytes = o.max_body_bytes;
  if (ok && args->Has("job-memory-limit")) {
    auto bytes = ParseByteSize(args->Get("job-memory-limit"));
    if (!bytes || *bytes < (16u << 20)) {
      ok = false;
      error = "option --job-memory-limit expects a size of at least 16M such as 512M or 2G, got \"" +
              args->Get("job-memory-limit") + "\"";
    } else {
      o.job_memory_limit_bytes = *bytes;
    }
  }
  if (!ok) {
    std::fprintf(stderr, "mcbench serve: %s\n", error.c_str());
    return kExitBadInput;
  }
  auto data = LoadDataRoot(args->Get("data"), &error);
  auto catalog = data ? LoadCatalog(&error) : std::nullopt;
  o.plugin_dirs = args->GetAll(kPluginDirOption);
  auto filters = catalog ? LoadFilters(o.plugin_dirs, &error) : std::nullopt;
  if (!filters) {
    std::fprintf(stderr, "mcbench serve: %s\n", error.c_str());
    return kExitBadInput;
  }

  // Every thread started from here on inherits this mask; only sigwait below sees the signals.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  auto service = serve::Service::Create(o, std::move(*data), std::move(*catalog), stderr, &error,
                                        std::move(*filters));
  if (!service) {
    std::fprintf(stderr, "mcbench serve: %s\n", error.c_str());
    return kExitFailure;
  }
  if (service->Bind(&error) == 0) {
    std::fprintf(stderr, "mcbench serve: %s\n", error.c_str());
    return kExitFailure;
  }
  std::printf("listening on http://%s:%d\n", o.host.c_str(), service->port());
  std::printf("dashboard: http://%s:%d/\n", o.host.c_str(), service->port());
  std::fflush(stdout);
  service->RunInBackground();
  int sig = 0;
  sigwait(&signals, &sig);
  std::fprintf(stderr, "{\"event\":\"signal\",\"signal\":%d}\n", sig);
  service->Stop();
  return kExitOk;
}

}  // namespace mcb::cli
