#include "serve/http_front.h"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <system_error>
#include <thread>

#include "serve/deadline_stream.h"
#include "serve/json_codec.h"

namespace mcb::serve {
namespace {

std::string RawResponse(int status, const char* reason, const std::string& code,
                        const std::string& message) {
  const std::string body = ErrorBody(HttpError{status, code, message, std::nullopt});
  return "HTTP/1.1 " + std::to_string(status) + " " + reason +
         "\r\nContent-Type: application/json\r\nConnection: close\r\n" +
         (status == 503 ? "Retry-After: 1\r\n" : "") +
         "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
}

// The stream of the connection this thread serves (each connection has its own thread), for
// the logger, which cpp-httplib calls without it.
thread_local const DeadlineStream* t_stream = nullptr;

}  // namespace

void HttpFront::SetRequestLogger(httplib::Logger logger) {
  set_logger([logger = std::move(logger)](const httplib::Request& req, const httplib::Response& res) {
    if (t_stream != nullptr && t_stream->timed_out()) {
      httplib::Response cut = res;
      cut.status = 408;
      return logger(req, cut);
    }
    logger(req, res);
  });
}

HttpFront::HttpFront(FrontOptions options) : options_(options), table_(options.limits) {}

HttpFront::~HttpFront() { Shutdown(); }

int HttpFront::Bind(const std::string& host, int port, std::string* error) {
  listen_ = ListenSocket::Open(host, port, options_.backlog, error);
  return listen_.fd() < 0 ? 0 : listen_.port();
}

void HttpFront::Serve() {
  serving_ = true;
  while (!stopping_) {
    pollfd p{listen_.fd(), POLLIN, 0};
    if (p.fd < 0) break;
    const int rc = poll(&p, 1, 100);  // wakes now and then to see stopping_
    if (rc <= 0) continue;
    const int fd = accept4(listen_.fd(), nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS || errno == ENOMEM)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      continue;
    }
    Accept(fd);
  }
  serving_ = false;
}

void HttpFront::Accept(int fd) {
  const ConnectionTable::Admission admission = table_.Admit(fd, PeerAddress(fd));
  if (admission.kind == ConnectionTable::Kind::kRefused) {
    const std::string text = RawResponse(503, "Service Unavailable", "too_many_connections",
                                         "the server has too many connections open; retry later");
    (void)!send(fd, text.data(), text.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    // Read what the client already sent, so close() ends with FIN rather than a reset that
    // could discard the 503 before the client reads it.
    char drain[4096];
    while (recv(fd, drain, sizeof drain, MSG_DONTWAIT) > 0) {
    }
    shutdown(fd, SHUT_WR);
    close(fd);
    return;
  }
  {
    std::lock_guard lock(threads_mutex_);
    ++threads_;
  }
  try {
    std::thread([this, fd, admission] { ServeConnection(fd, admission); }).detach();
  } catch (const std::system_error&) {  // no thread to be had: drop this connection only
    table_.Remove(admission.id);
    close(fd);
    std::lock_guard lock(threads_mutex_);
    --threads_;
    threads_cv_.notify_all();
  }
}

void HttpFront::ServeConnection(int fd, ConnectionTable::Admission admission) {
  const bool overflow = admission.kind == ConnectionTable::Kind::kOverflow;
  DeadlineStream stream(fd, options_.write_timeout);
  t_stream = &stream;
  for (std::size_t served = 0; !stopping_; ++served) {
    if (!overflow) table_.SetIdle(admission.id, true);
    const bool arrived =
        stream.WaitForRequest(overflow ? options_.overflow_timeout : options_.keep_alive_timeout);
    if (!overflow) table_.SetIdle(admission.id, false);
    if (!arrived) break;
    const auto timeout = overflow ? options_.overflow_timeout : options_.request_timeout;
    stream.StartRequest(DeadlineStream::Clock::now() + timeout);
    const bool last = overflow || stopping_ || served + 1 >= options_.keep_alive_max_requests;
    bool closed = false;
    const bool ok = process_request(stream, last, closed, [overflow](httplib::Request& req) {
      req.headers.erase(kOverflowHeader);  // only this front sets it
      if (overflow) req.set_header(kOverflowHeader, "1");
    });
    if (stream.timed_out()) {
      ++timeouts_;
      char seconds[32];
      std::snprintf(seconds, sizeof seconds, "%g", static_cast<double>(timeout.count()) / 1000.0);
      stream.WriteRaw(RawResponse(408, "Request Timeout", "request_timeout",
                                  std::string("the request line, headers and body must arrive within ") +
                                      seconds + " s; closing the connection"));
      break;
    }
    if (!ok || closed || last) break;
  }
  t_stream = nullptr;
  table_.Remove(admission.id);
  if (stream.timed_out()) {
    // The client may still be sending (a dribbled header, a slow body): closing with its bytes
    // unread would reset the connection, and a reset can discard the 408 before the client
    // reads it. Lingering close (RFC 9112 9.6): end our side, read and drop what still comes
    // for a bounded time, then close.
    shutdown(fd, SHUT_WR);
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
    char drain[4096];
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
      pollfd p{fd, POLLIN, 0};
      if (left.count() <= 0 || poll(&p, 1, static_cast<int>(left.count())) <= 0) break;
      if (recv(fd, drain, sizeof drain, MSG_DONTWAIT) <= 0) break;
    }
  } else {
    shutdown(fd, SHUT_RDWR);
  }
  close(fd);
  std::lock_guard lock(threads_mutex_);
  --threads_;
  threads_cv_.notify_all();
}

void HttpFront::Shutdown() {
  if (stopping_.exchange(true)) {
    std::unique_lock lock(threads_mutex_);
    threads_cv_.wait(lock, [&] { return threads_ == 0; });
    return;
  }
  while (serving_) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  listen_.Close();
  table_.CloseIdle();
  std::unique_lock lock(threads_mutex_);
  if (!threads_cv_.wait_for(lock, std::chrono::seconds(5), [&] { return threads_ == 0; })) {
    table_.CloseAll();
    threads_cv_.wait(lock, [&] { return threads_ == 0; });
  }
}

}  // namespace mcb::serve
