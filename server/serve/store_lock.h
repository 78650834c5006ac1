#pragma once
// One service per database: an exclusive advisory lock (flock) on "<db>.lock", held for the
// life of the service. A second `mcbench serve` on the same --db is refused with a message
// naming the holder's pid, instead of both running the same jobs. The lock file is opened
// O_CLOEXEC, so worker processes (which open the database itself) never hold it, and the
// kernel drops it when the holder dies, even by SIGKILL: no stale lock to clean up.
#include <memory>
#include <string>

namespace mcb::serve {

class StoreLock {
 public:
  // nullptr with *error set when another process holds the lock or the file cannot be opened.
  static std::unique_ptr<StoreLock> Acquire(const std::string& db_path, std::string* error);
  ~StoreLock();  // releases
  StoreLock(const StoreLock&) = delete;
  StoreLock& operator=(const StoreLock&) = delete;

 private:
  explicit StoreLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace mcb::serve
