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
    "                     [--executor local|slurm] [--slurm-partition P]\n"
    "                     [--slurm-shards N | --slurm-trials-per-shard T] [--slurm-work-dir DIR]\n"
    "  --port 0 picks a free port; --token (or $MCBENCH_TOKEN) requires\n"
    "  \"Authorization: Bearer T\" on /v1/jobs* and /v1/scenarios; --threads 0 uses every core\n"
    "  Each job runs in its own worker process; a worker that crashes fails its job only.\n"
    "  --job-timeout SECONDS   a job running longer is killed and failed (0: no timeout)\n"
    "  --job-memory-limit N    address-space limit of each worker (RLIMIT_AS), bytes or with a\n"
    "                          suffix K, M, G (1024-based), e.g. 512M, 2G (default: none)\n"
    "  --plugin-dir DIR        load estimator plugins (*.so) from DIR (repeatable; also\n"
    "                          $MCBENCH_PLUGIN_PATH); GET /v1/filters lists every estimator\n"
    "  Connections: [--request-timeout 10] [--keep-alive-timeout 5] [--max-connections 256]\n"
    "               [--max-connections-per-client 64]\n"
    "  --request-timeout S     a request's line, headers and body must arrive within S seconds\n"
    "                          (else 408); idle keep-alive connections close after\n"
    "                          --keep-alive-timeout S, and first when a limit is reached\n"
    "  Retention: [--retain-days 30] [--max-jobs 10000] (0: no limit); finished jobs past\n"
    "             either are purged in the background\n"
    "  --executor local|slurm  where jobs run: a worker process each (local, the default) or a\n"
    "                          Slurm job array each (--workers then defaults to 16 jobs at\n"
    "                          once; sbatch, sacct/scontrol and scancel on PATH; the binary,\n"
    "                          data root and work directory on a shared filesystem)\n"
    "  --slurm-partition P     partition of the arrays (default: the cluster's default)\n"
    "  --slurm-shards N        shards (array tasks) per job, or\n"
    "  --slurm-trials-per-shard T  about T trials per shard (default 10000; at most 1000 shards)\n"
    "  --slurm-work-dir DIR    one directory per job: spec, script, shard results, logs\n"
    "                          (default: slurm/ beside the database)\n"
    "  --slurm-max-attempts 3  runs of one shard, the first included, before the job fails\n"
    "  --slurm-cpus-per-task 1 --slurm-time T --slurm-poll-ms 2000\n"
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
                           {"request-timeout"}, {"keep-alive-timeout"}, {"max-connections"},
                           {"max-connections-per-client"}, {"retain-days"}, {"max-jobs"},
                           {"executor"}, {"slurm-partition"}, {"slurm-shards"},
                           {"slurm-trials-per-shard"}, {"slurm-work-dir"}, {"slurm-max-attempts"},
                           {"slurm-cpus-per-task"}, {"slurm-time"}, {"slurm-poll-ms"},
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
  int_option("slurm-shards", 1, 1000, &o.slurm_shards);
  int_option("slurm-trials-per-shard", 1, 1'000'000'000, &o.slurm_trials_per_shard);
  int_option("slurm-max-attempts", 1, 100, &o.slurm_max_attempts);
  int_option("slurm-cpus-per-task", 1, 1024, &o.slurm_cpus_per_task);
  int_option("slurm-poll-ms", 100, 3'600'000, &o.slurm_poll_ms);
  o.executor = args->Get("executor", o.executor);
  // A slurm job waits on the cluster, not on this machine: follow many at once by default.
  if (o.executor == "slurm" && !args->Has("workers")) o.workers = 16;
  o.slurm_partition = args->Get("slurm-partition");
  o.slurm_work_dir = args->Get("slurm-work-dir");
  o.slurm_time = args->Get("slurm-time");
  if (ok && o.executor != "local" && o.executor != "slurm") {
    ok = false;
    error = "option --executor expects local or slurm, got \"" + o.executor + "\"";
  }
  if (ok && args->Has("slurm-shards") && args->Has("slurm-trials-per-shard")) {
    ok = false;
    error = "options --slurm-shards and --slurm-trials-per-shard exclude each other; give one";
  }
  for (const char* name : {"slurm-partition", "slurm-shards", "slurm-trials-per-shard", "slurm-work-dir",
                           "slurm-max-attempts", "slurm-cpus-per-task", "slurm-time", "slurm-poll-ms"}) {
    if (ok && args->Has(name) && o.executor != "slurm") {
      ok = false;
      error = std::string("option --") + name + " needs --executor slurm";
    }
  }
  int_option("trace-timeout", 1, 24LL * 3600, &o.trace_timeout_s);
  o.web_dir = args->Get("web-dir");
  o.limits.max_spec_bytes = o.max_body_bytes;
  std::int64_t request_timeout_s = o.request_timeout_ms / 1000;
  std::int64_t keep_alive_timeout_s = o.keep_alive_timeout_ms / 1000;
  int_option("request-timeout", 1, 3600, &request_timeout_s);
  int_option("keep-alive-timeout", 1, 3600, &keep_alive_timeout_s);
  o.request_timeout_ms = request_timeout_s * 1000;
  o.keep_alive_timeout_ms = keep_alive_timeout_s * 1000;
  int_option("max-connections", 1, 100'000, &o.max_connections);
  int_option("max-connections-per-client", 1, 100'000, &o.max_connections_per_client);
  int_option("retain-days", 0, 100'000, &o.retain_days);
  int_option("max-jobs", 0, 1'000'000'000, &o.max_jobs);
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
