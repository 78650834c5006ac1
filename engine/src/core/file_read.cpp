#include "mcb/core/file_read.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace mcb {
namespace {

// Closes the descriptor on every return path.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }

 private:
  int fd_;
};

const char* KindName(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  return "not a regular file";
}

}  // namespace

Expected<std::string> ReadFileBytes(const std::filesystem::path& file, const std::string& display_name,
                                    NonRegularFile non_regular) {
  auto error = [&](const std::string& message) { return InputError{display_name, message, "bad_data"}; };
  // O_NONBLOCK: opening a FIFO without a writer must not hang before it is refused (it does
  // nothing to a regular file). Without it for the pipes the command line may name.
  const int flags = O_RDONLY | O_CLOEXEC | (non_regular == NonRegularFile::kRefuse ? O_NONBLOCK : 0);
  Fd fd(::open(file.c_str(), flags));
  if (fd.get() < 0) return error(std::string("cannot open the file: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) return error(std::string("cannot read the file: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) return error("cannot read the file: it is a directory");
  const bool regular = S_ISREG(st.st_mode);
  if (!regular && non_regular == NonRegularFile::kRefuse)
    return error(std::string("cannot read the file: it is ") + KindName(st.st_mode) +
                 ", not a regular file");
  std::string bytes;
  if (regular && st.st_size > 0) bytes.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd.get(), buf, sizeof buf);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      return error("cannot read the file after " + std::to_string(bytes.size()) +
                   " bytes: " + std::strerror(errno));
    }
    bytes.append(buf, static_cast<std::size_t>(n));
  }
  return bytes;
}

}  // namespace mcb
