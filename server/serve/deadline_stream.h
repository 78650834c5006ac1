#pragma once
// A cpp-httplib Stream over one accepted socket whose reads share one deadline per request:
// the request line, headers and body must all arrive before it, however slowly the bytes
// trickle (cpp-httplib's own stream only bounds each recv, so one byte every few seconds holds
// a thread forever). Once a read has missed the deadline, timed_out() is true and further
// writes through the Stream are dropped, so the server's own answer is the 408 the front
// writes (WriteRaw) rather than a misleading 400. Writes wait at most `write_timeout` for the
// socket each time. Reads are buffered (cpp-httplib reads request lines a byte at a time).
#include <httplib.h>

#include <array>
#include <chrono>
#include <cstddef>
#include <string>

namespace mcb::serve {

class DeadlineStream : public httplib::Stream {
 public:
  using Clock = std::chrono::steady_clock;
  // `idle_timeout`: the longest wait for any one read; missing it is a plain read failure
  // (cpp-httplib answers it itself, e.g. 400 for a body that never comes), as in cpp-httplib.
  DeadlineStream(int fd, std::chrono::milliseconds write_timeout,
                 std::chrono::milliseconds idle_timeout = std::chrono::seconds(5));

  // Starts a request: reads from now on must finish by `deadline`.
  void StartRequest(Clock::time_point deadline);
  // Waits up to `timeout` for the first byte of the next request (buffered bytes count).
  // False on timeout, on EOF and when the socket was shut down.
  bool WaitForRequest(std::chrono::milliseconds timeout);
  bool timed_out() const { return timed_out_; }
  // Writes `text` straight to the socket (bounded by the write timeout), whatever timed_out().
  void WriteRaw(const std::string& text);

  bool is_readable() const override;
  bool is_writable() const override;
  ssize_t read(char* ptr, size_t size) override;
  ssize_t write(const char* ptr, size_t size) override;
  void get_remote_ip_and_port(std::string& ip, int& port) const override;
  void get_local_ip_and_port(std::string& ip, int& port) const override;
  socket_t socket() const override { return fd_; }

 private:
  // poll() for `events` until `until`; true when ready.
  bool WaitFor(short events, Clock::time_point until) const;
  ssize_t SendAll(const char* ptr, size_t size);

  const int fd_;
  const std::chrono::milliseconds write_timeout_, idle_timeout_;
  Clock::time_point deadline_ = Clock::time_point::max();
  bool timed_out_ = false;
  std::array<char, 4096> buffer_{};
  std::size_t begin_ = 0, end_ = 0;
};

// "127.0.0.1" for a connected socket's peer ("" when unknown); the port goes to *port.
std::string PeerAddress(int fd, int* port = nullptr);

}  // namespace mcb::serve
