#pragma once
// The service's HTTP front: our own listening socket and accept loop in front of cpp-httplib's
// request parser and handlers (httplib::Server::process_request), because cpp-httplib 0.11
// has no deadline for a whole request, no per-client limit, a fixed pool of 8 threads and a
// listen backlog of 5 (eight slow clients stopped the API; 200 idle sockets delayed a health
// check by 46 s). Here:
//   - each admitted connection is served by its own thread, so a slow client holds only its
//     own; ConnectionTable bounds how many there are, in all and per client address, closing
//     idle keep-alive connections first under pressure;
//   - a request's line, headers and body must all arrive within `request_timeout`
//     (DeadlineStream), else 408 and the connection is closed; a kept-alive connection waits
//     `keep_alive_timeout` for its next request;
//   - a connection past the limits with nothing idle to close is an overflow connection: one
//     request within `overflow_timeout`, marked with kOverflowHeader so the service answers
//     only health and metrics (503 otherwise); past `limits.max_overflow` of them a new
//     connection gets an immediate 503 and is closed.
// Routes, error handler and logger are set on it as on any httplib::Server.
//
//   HttpFront front(options);  front.Get(...);
//   int port = front.Bind("127.0.0.1", 0, &error);
//   std::thread t([&] { front.Serve(); });  ...  front.Shutdown(); t.join();
#include <httplib.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>

#include "serve/connection_table.h"
#include "serve/listen_socket.h"

namespace mcb::serve {

struct FrontOptions {
  int backlog = 1024;  // the kernel caps it at net.core.somaxconn
  ConnectionLimits limits;
  std::chrono::milliseconds request_timeout{10'000};
  std::chrono::milliseconds keep_alive_timeout{5'000};
  std::chrono::milliseconds overflow_timeout{2'000};
  std::chrono::milliseconds write_timeout{5'000};  // per write while the client reads slowly
  std::size_t keep_alive_max_requests = 1000;
};

class HttpFront : public httplib::Server {
 public:
  // Set (to "1") on the requests of an overflow connection, removed from every other request.
  static constexpr const char* kOverflowHeader = "MCB-Overflow-Connection";

  explicit HttpFront(FrontOptions options);
  ~HttpFront() override;  // Shutdown()

  // Binds and listens; returns the port, or 0 with *error (e.g. the port is in use).
  int Bind(const std::string& host, int port, std::string* error);
  // Accepts until Shutdown(). Call after Bind().
  void Serve();
  bool serving() const { return serving_; }
  // Stops accepting, closes idle connections, lets requests in progress finish (a few
  // seconds at most), then closes the rest and waits for their threads. Idempotent.
  void Shutdown();

  // Use instead of set_logger: a request cut off by its deadline is logged as the 408 the
  // client gets (cpp-httplib would log the 400 it meant to send).
  void SetRequestLogger(httplib::Logger logger);

  ConnectionCounts Counts() { return table_.Counts(); }
  std::uint64_t request_timeouts() const { return timeouts_; }

 private:
  void Accept(int fd);
  void ServeConnection(int fd, ConnectionTable::Admission admission);

  const FrontOptions options_;
  ListenSocket listen_;
  ConnectionTable table_;
  std::atomic<bool> stopping_{false}, serving_{false};
  std::atomic<std::uint64_t> timeouts_{0};
  std::mutex threads_mutex_;
  std::condition_variable threads_cv_;
  std::size_t threads_ = 0;
};

}  // namespace mcb::serve
