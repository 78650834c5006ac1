// fork/exec of a worker. Between fork and exec the child only makes async-signal-safe calls
// (the service is multithreaded): everything it needs is prepared before fork.
#include "serve/worker_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace mcb::serve {
namespace {

constexpr int kReportFd = 3;

[[noreturn]] void ExecChild(int report_write, pid_t parent, const std::vector<char*>& argv,
                            std::uint64_t memory_limit) {
  if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent) _exit(126);
  sigset_t all;
  sigemptyset(&all);
  sigprocmask(SIG_SETMASK, &all, nullptr);  // the service blocks SIGTERM/SIGINT for sigwait
  signal(SIGPIPE, SIG_DFL);
  if (dup2(report_write, kReportFd) < 0) _exit(126);
  dup2(STDERR_FILENO, STDOUT_FILENO);  // the service's stdout is not for workers
  // Close everything else (listening socket, other workers' pipes, the database).
  if (syscall(SYS_close_range, kReportFd + 1, ~0U, 0) != 0)
    for (int fd = kReportFd + 1; fd < 4096; ++fd) close(fd);
  if (memory_limit > 0) {
    rlimit limit{static_cast<rlim_t>(memory_limit), static_cast<rlim_t>(memory_limit)};
    if (setrlimit(RLIMIT_AS, &limit) != 0) _exit(126);
  }
  execv(argv[0], argv.data());
  _exit(127);
}

}  // namespace

std::string SignalName(int signal) {
  switch (signal) {
    case SIGSEGV: return "SIGSEGV";
    case SIGKILL: return "SIGKILL";
    case SIGABRT: return "SIGABRT";
    case SIGTERM: return "SIGTERM";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGINT: return "SIGINT";
    case SIGPIPE: return "SIGPIPE";
    case SIGXCPU: return "SIGXCPU";
    default: return "signal " + std::to_string(signal);
  }
}

std::optional<WorkerProcess> WorkerProcess::Start(const WorkerLaunch& command,
                                                  std::string* error) {
  std::vector<std::string> args = {command.executable, "worker", "--db", command.db_path,
                                   "--job", command.job_id, "--report-fd",
                                   std::to_string(kReportFd)};
  if (!command.data_root.empty()) args.insert(args.end(), {"--data", command.data_root});
  if (command.threads > 0) args.insert(args.end(), {"--threads", std::to_string(command.threads)});
  args.insert(args.end(), command.extra_args.begin(), command.extra_args.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    *error = std::string("cannot create the worker's pipe: ") + std::strerror(errno);
    return std::nullopt;
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    *error = std::string("cannot start a worker process: ") + std::strerror(errno);
    close(fds[0]);
    close(fds[1]);
    return std::nullopt;
  }
  if (pid == 0) ExecChild(fds[1], parent, argv, command.memory_limit_bytes);
  close(fds[1]);
  return WorkerProcess(pid, fds[0]);
}

WorkerProcess::WorkerProcess(WorkerProcess&& other) noexcept
    : pid_(std::exchange(other.pid_, -1)), fd_(std::exchange(other.fd_, -1)),
      reaped_(std::exchange(other.reaped_, true)), parser_(std::move(other.parser_)) {}

WorkerProcess::~WorkerProcess() {
  if (pid_ > 0 && !reaped_) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  if (fd_ >= 0) close(fd_);
}

bool WorkerProcess::Poll(std::chrono::milliseconds wait) {
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLIN, 0};
  const int ready = poll(&p, 1, static_cast<int>(wait.count()));
  if (ready <= 0) return true;  // timeout (or EINTR): still running
  char buf[65536];
  const ssize_t n = read(fd_, buf, sizeof buf);
  if (n < 0 && (errno == EINTR || errno == EAGAIN)) return true;
  if (n <= 0) {
    close(fd_);
    fd_ = -1;
    return false;
  }
  parser_.Feed(std::string_view(buf, static_cast<std::size_t>(n)));
  return true;
}

void WorkerProcess::Signal(int signal) {
  if (pid_ > 0 && !reaped_) kill(pid_, signal);
}

WorkerExit WorkerProcess::Wait() {
  WorkerExit exit;
  if (pid_ <= 0 || reaped_) return exit;
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  reaped_ = true;
  if (WIFSIGNALED(status)) {
    exit.signaled = true;
    exit.code = WTERMSIG(status);
  } else {
    exit.code = WEXITSTATUS(status);
  }
  return exit;
}

}  // namespace mcb::serve
