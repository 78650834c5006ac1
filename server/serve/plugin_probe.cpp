// fork, load in the child, _exit; the parent polls waitpid until the deadline.
#include "serve/plugin_probe.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <thread>

#include "mcb/plugin/plugin_library.h"
#include "serve/worker_process.h"

namespace mcb::serve {

std::string ProbePluginLibrary(const std::filesystem::path& library,
                               std::chrono::milliseconds timeout) {
  std::fflush(nullptr);  // nothing buffered is written twice
  const pid_t pid = fork();
  if (pid < 0) return std::string("cannot start a process to load it in: ") + std::strerror(errno);
  if (pid == 0) {
    // _exit: no atexit handlers or static destructors of the parent run in the child.
    const bool loaded = LoadPluginLibrary(library).ok();
    _exit(loaded ? 0 : 1);
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto pause = std::chrono::milliseconds(1);
  int status = 0;
  while (true) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR)
      return std::string("cannot wait for the process it was loaded in: ") + std::strerror(errno);
    if (std::chrono::steady_clock::now() >= deadline) {
      kill(pid, SIGKILL);
      while (waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
      }
      const auto ms = timeout.count();
      return "did not finish loading within " +
             (ms % 1000 == 0 ? std::to_string(ms / 1000) + " s" : std::to_string(ms) + " ms") +
             " (its entry point or a static constructor does not return)";
    }
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::milliseconds(50));
  }
  if (WIFSIGNALED(status))
    return "crashed while loading (" + SignalName(WTERMSIG(status)) +
           "): its entry point or a static constructor failed";
  return "";
}

}  // namespace mcb::serve
