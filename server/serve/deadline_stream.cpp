#include "serve/deadline_stream.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace mcb::serve {
namespace {

std::string AddressOf(const sockaddr_storage& addr, int* port) {
  char text[INET6_ADDRSTRLEN] = {};
  if (addr.ss_family == AF_INET) {
    const auto* a = reinterpret_cast<const sockaddr_in*>(&addr);
    inet_ntop(AF_INET, &a->sin_addr, text, sizeof text);
    if (port) *port = ntohs(a->sin_port);
  } else if (addr.ss_family == AF_INET6) {
    const auto* a = reinterpret_cast<const sockaddr_in6*>(&addr);
    inet_ntop(AF_INET6, &a->sin6_addr, text, sizeof text);
    if (port) *port = ntohs(a->sin6_port);
  }
  return text;
}

}  // namespace

std::string PeerAddress(int fd, int* port) {
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  if (getpeername(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return "";
  return AddressOf(addr, port);
}

DeadlineStream::DeadlineStream(int fd, std::chrono::milliseconds write_timeout,
                               std::chrono::milliseconds idle_timeout)
    : fd_(fd), write_timeout_(write_timeout), idle_timeout_(idle_timeout) {}

void DeadlineStream::StartRequest(Clock::time_point deadline) {
  deadline_ = deadline;
  timed_out_ = false;
}

bool DeadlineStream::WaitFor(short events, Clock::time_point until) const {
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now());
    if (left.count() <= 0 && until != Clock::time_point::max()) return false;
    pollfd p{fd_, events, 0};
    const int ms = until == Clock::time_point::max()
                       ? -1
                       : static_cast<int>(std::min<long long>(left.count() + 1, 60'000));
    const int rc = poll(&p, 1, ms);
    if (rc > 0) return true;  // ready, or an error/hangup the next recv/send reports
    if (rc < 0 && errno != EINTR) return false;
  }
}

bool DeadlineStream::WaitForRequest(std::chrono::milliseconds timeout) {
  if (begin_ < end_) return true;
  if (!WaitFor(POLLIN, Clock::now() + timeout)) return false;
  const ssize_t n = recv(fd_, buffer_.data(), buffer_.size(), 0);
  if (n <= 0) return false;
  begin_ = 0;
  end_ = static_cast<std::size_t>(n);
  return true;
}

bool DeadlineStream::is_readable() const {
  return begin_ < end_ || WaitFor(POLLIN, std::min(deadline_, Clock::now() + idle_timeout_));
}

bool DeadlineStream::is_writable() const {
  return WaitFor(POLLOUT, Clock::now() + write_timeout_);
}

ssize_t DeadlineStream::read(char* ptr, size_t size) {
  if (begin_ == end_) {
    if (!WaitFor(POLLIN, std::min(deadline_, Clock::now() + idle_timeout_))) {
      timed_out_ = Clock::now() >= deadline_;
      return -1;
    }
    ssize_t n = 0;
    do n = recv(fd_, buffer_.data(), buffer_.size(), 0);
    while (n < 0 && errno == EINTR);
    if (n <= 0) return n;
    begin_ = 0;
    end_ = static_cast<std::size_t>(n);
  }
  const std::size_t take = std::min(size, end_ - begin_);
  std::memcpy(ptr, buffer_.data() + begin_, take);
  begin_ += take;
  return static_cast<ssize_t>(take);
}

ssize_t DeadlineStream::SendAll(const char* ptr, size_t size) {
  std::size_t sent = 0;
  while (sent < size) {
    if (!is_writable()) return -1;
    const ssize_t n = send(fd_, ptr + sent, size - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return -1;
    sent += static_cast<std::size_t>(n);
  }
  return static_cast<ssize_t>(sent);
}

ssize_t DeadlineStream::write(const char* ptr, size_t size) {
  if (timed_out_) return -1;
  return SendAll(ptr, size);
}

void DeadlineStream::WriteRaw(const std::string& text) { SendAll(text.data(), text.size()); }

void DeadlineStream::get_remote_ip_and_port(std::string& ip, int& port) const {
  ip = PeerAddress(fd_, &port);
}

void DeadlineStream::get_local_ip_and_port(std::string& ip, int& port) const {
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  if (getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len) == 0) ip = AddressOf(addr, &port);
}

}  // namespace mcb::serve
