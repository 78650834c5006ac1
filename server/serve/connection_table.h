#pragma once
// Admission of TCP connections: at most `max_total` at once and `max_per_client` from one
// client address. A connection is "idle" while it waits for the first byte of a request (new,
// or kept alive between requests). When a limit is reached, the oldest idle connection (of
// that client, else of anyone for the total) is closed to make room: an idle socket costs the
// server a slot and nothing else, so it goes first. When nothing is idle, the newcomer is an
// "overflow" connection: served one request with a short deadline, and only the health and
// metrics routes answer (the others get 503), so a monitor still sees the service while slow
// or busy clients hold every slot. Past `max_overflow` of those it is refused outright.
//
// Closing a connection here means shutdown(2) of its socket, which wakes the thread serving it;
// that thread closes the descriptor after Remove(), so a descriptor is never reused while the
// table still names it. Thread-safe.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <list>
#include <map>
#include <mutex>
#include <string>

namespace mcb::serve {

struct ConnectionLimits {
  std::size_t max_total = 256;
  std::size_t max_per_client = 64;
  std::size_t max_overflow = 16;
};

struct ConnectionCounts {
  std::size_t open = 0, overflow_open = 0;
  std::uint64_t accepted_total = 0, evicted_total = 0, overflow_total = 0, refused_total = 0;
};

class ConnectionTable {
 public:
  enum class Kind { kAdmitted, kOverflow, kRefused };
  struct Admission {
    Kind kind = Kind::kRefused;
    std::uint64_t id = 0;  // for SetIdle/Remove (kAdmitted and kOverflow)
  };

  explicit ConnectionTable(ConnectionLimits limits) : limits_(limits) {}

  // A new connection on `fd` from `client` (its address, without the port); starts idle.
  Admission Admit(int fd, const std::string& client);
  void SetIdle(std::uint64_t id, bool idle);
  void Remove(std::uint64_t id);
  // Shuts down every idle connection (busy ones finish their request first); for a stop.
  void CloseIdle();
  // Shuts down every connection.
  void CloseAll();
  ConnectionCounts Counts();

 private:
  struct Entry {
    int fd = -1;
    std::string client;
    bool idle = true, overflow = false;
    std::list<std::uint64_t>::iterator idle_pos;  // in idle_ when idle
  };
  // The oldest idle connection (of `client`, or of anyone when empty), shut down and marked
  // busy so it is not picked twice; false when there is none.
  bool EvictOldestIdle(const std::string& client);

  const ConnectionLimits limits_;
  std::mutex mutex_;
  std::map<std::uint64_t, Entry> entries_;
  std::map<std::string, std::size_t> per_client_;
  std::list<std::uint64_t> idle_;  // oldest first
  std::uint64_t next_id_ = 1;
  ConnectionCounts counts_;
};

}  // namespace mcb::serve
