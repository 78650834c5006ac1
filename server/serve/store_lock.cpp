// flock(2) on a side file: SQLite's own locks are per transaction and shared with the worker
// processes, so they cannot say "one service".
#include "serve/store_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

namespace mcb::serve {

std::unique_ptr<StoreLock> StoreLock::Acquire(const std::string& db_path, std::string* error) {
  const std::string path = db_path + ".lock";
  if (const auto dir = std::filesystem::path(db_path).parent_path(); !dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);  // JobStore::Open reports a failure here
  }
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    *error = "cannot open the lock file " + path + ": " + std::strerror(errno);
    return nullptr;
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char holder[32] = {};
    const ssize_t n = pread(fd, holder, sizeof holder - 1, 0);
    std::string pid = n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : "";
    while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
    close(fd);
    if (err == EWOULDBLOCK) {
      *error = "the database " + db_path + " is in use by another mcbench serve" +
               (pid.empty() ? "" : " (pid " + pid + ")") + "; one service per database (lock file " +
               path + ")";
    } else {
      *error = "cannot lock " + path + ": " + std::strerror(err);
    }
    return nullptr;
  }
  const std::string pid = std::to_string(getpid()) + "\n";
  if (ftruncate(fd, 0) != 0 || pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    // The pid is only a hint for the message above; the lock itself is held.
  }
  return std::unique_ptr<StoreLock>(new StoreLock(fd));
}

StoreLock::~StoreLock() {
  if (fd_ >= 0) close(fd_);  // closing the last descriptor releases the flock
}

}  // namespace mcb::serve
