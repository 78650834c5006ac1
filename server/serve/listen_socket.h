#pragma once
// The service's listening TCP socket. Unlike cpp-httplib's own (SO_REUSEPORT, backlog 5), it
// sets only SO_REUSEADDR, so a port another process listens on is an error ("in use") instead
// of the kernel splitting clients between two servers, and its backlog holds a burst of
// connections.
#include <string>

namespace mcb::serve {

class ListenSocket {
 public:
  // Binds host:port (port 0: any free port) and listens. nullopt-like: fd() < 0 with *error.
  static ListenSocket Open(const std::string& host, int port, int backlog, std::string* error);
  ListenSocket() = default;
  ListenSocket(ListenSocket&& other) noexcept;
  ListenSocket& operator=(ListenSocket&& other) noexcept;
  ListenSocket(const ListenSocket&) = delete;
  ListenSocket& operator=(const ListenSocket&) = delete;
  ~ListenSocket();

  int fd() const { return fd_; }
  int port() const { return port_; }
  // Wakes a thread blocked in accept/poll on it (shutdown), then closes.
  void Close();

 private:
  int fd_ = -1;
  int port_ = 0;
};

}  // namespace mcb::serve
