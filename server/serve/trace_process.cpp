// fork/exec of `mcbench trace`; between fork and exec the child makes only async-signal-safe
// calls (the service is multithreaded), as in worker_process.cpp.
#include "serve/trace_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mcb/core/file_read.h"
#include "serve/worker_process.h"

namespace mcb::serve {
namespace {

constexpr std::size_t kMaxMessageBytes = 64 * 1024;

[[noreturn]] void ExecChild(int out_fd, pid_t parent, const std::vector<char*>& argv,
                            std::uint64_t memory_limit) {
  if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent) _exit(126);
  sigset_t all;
  sigemptyset(&all);
  sigprocmask(SIG_SETMASK, &all, nullptr);
  signal(SIGPIPE, SIG_DFL);
  if (dup2(out_fd, STDOUT_FILENO) < 0 || dup2(out_fd, STDERR_FILENO) < 0) _exit(126);
  if (syscall(SYS_close_range, 3, ~0U, 0) != 0)
    for (int fd = 3; fd < 4096; ++fd) close(fd);
  if (memory_limit > 0) {
    rlimit limit{static_cast<rlim_t>(memory_limit), static_cast<rlim_t>(memory_limit)};
    if (setrlimit(RLIMIT_AS, &limit) != 0) _exit(126);
  }
  execv(argv[0], argv.data());
  _exit(127);
}

// The child's last non-empty line without the "mcbench trace: " prefix.
std::string LastLine(const std::string& output) {
  std::string last;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) last = line;
  const std::string prefix = "mcbench trace: ";
  if (last.rfind(prefix, 0) == 0) last = last.substr(prefix.size());
  return last;
}

class TempDir {
 public:
  TempDir() {
    std::string t = (std::filesystem::temp_directory_path() / "mcbench-trace-XXXXXX").string();
    if (mkdtemp(t.data()) != nullptr) path_ = t;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace

TraceOutcome RunTraceProcess(const TraceLaunch& launch) {
  TraceOutcome out;
  TempDir dir;
  if (dir.path().empty()) {
    out.message = std::string("cannot create a temporary directory: ") + std::strerror(errno);
    return out;
  }
  const auto spec_file = dir.path() / "spec.json", csv_file = dir.path() / "trace.csv";
  {
    std::ofstream f(spec_file);
    f << launch.spec_json;
    if (!f) {
      out.message = "cannot write " + spec_file.string();
      return out;
    }
  }
  std::vector<std::string> args = {launch.executable, "trace", spec_file.string(),
                                   "--point", std::to_string(launch.point),
                                   "--trial", std::to_string(launch.trial),
                                   "-o", csv_file.string()};
  if (!launch.data_root.empty()) args.insert(args.end(), {"--data", launch.data_root});
  args.insert(args.end(), launch.extra_args.begin(), launch.extra_args.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    out.message = std::string("cannot create a pipe: ") + std::strerror(errno);
    return out;
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    out.message = std::string("cannot start the trace process: ") + std::strerror(errno);
    return out;
  }
  if (pid == 0) ExecChild(fds[1], parent, argv, launch.memory_limit_bytes);
  close(fds[1]);

  std::string output;
  bool timed_out = false;
  const auto deadline = std::chrono::steady_clock::now() + launch.timeout;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      kill(pid, SIGKILL);
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
    if (ready <= 0) continue;
    char buf[4096];
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (n <= 0) break;
    if (output.size() < kMaxMessageBytes) output.append(buf, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    out.message = "the trace did not finish within " + std::to_string(launch.timeout.count()) +
                  " s and was stopped";
  } else if (WIFSIGNALED(status)) {
    out.message = "the trace process was killed by " + SignalName(WTERMSIG(status)) +
                  " (the estimator crashed or ran out of memory); the service is unaffected";
  } else if (WEXITSTATUS(status) == 2) {
    out.status = TraceOutcome::Status::kBadInput;
    out.message = LastLine(output);
  } else if (WEXITSTATUS(status) != 0) {
    out.message = "the trace process failed (exit " + std::to_string(WEXITSTATUS(status)) +
                  "): " + LastLine(output);
  } else {
    auto csv = ReadFileBytes(csv_file, "the trace process's output");
    out.status = csv.ok() ? TraceOutcome::Status::kOk : TraceOutcome::Status::kFailed;
    if (csv.ok()) out.csv = std::move(*csv);
    else out.message = "the trace process wrote no trace: " + csv.error().message;
  }
  return out;
}

}  // namespace mcb::serve
