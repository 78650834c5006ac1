#include "serve/connection_table.h"

#include <sys/socket.h>

namespace mcb::serve {

bool ConnectionTable::EvictOldestIdle(const std::string& client) {
  for (auto it = idle_.begin(); it != idle_.end(); ++it) {
    Entry& e = entries_.at(*it);
    if (!client.empty() && e.client != client) continue;
    char byte = 0;  // a request already waiting in the socket: not idle, its thread is late
    if (recv(e.fd, &byte, 1, MSG_PEEK | MSG_DONTWAIT) > 0) continue;
    shutdown(e.fd, SHUT_RDWR);
    e.idle = false;
    idle_.erase(it);
    ++counts_.evicted_total;
    return true;
  }
  return false;
}

ConnectionTable::Admission ConnectionTable::Admit(int fd, const std::string& client) {
  std::lock_guard lock(mutex_);
  bool room = true;
  // Evicted connections leave the counts only when their threads Remove() them, so a limit
  // may be passed by the few being closed right now; that is what lets the newcomer in at once.
  const auto mine = per_client_.find(client);
  if (mine != per_client_.end() && mine->second >= limits_.max_per_client)
    room = EvictOldestIdle(client);
  if (room && entries_.size() - counts_.overflow_open >= limits_.max_total)
    room = EvictOldestIdle("");
  Admission a;
  if (!room) {
    if (counts_.overflow_open >= limits_.max_overflow) {
      ++counts_.refused_total;
      return a;
    }
    a.kind = Kind::kOverflow;
  } else {
    a.kind = Kind::kAdmitted;
  }
  a.id = next_id_++;
  Entry e;
  e.fd = fd;
  e.client = client;
  e.overflow = a.kind == Kind::kOverflow;
  if (e.overflow) {
    e.idle = false;  // never evicted: it is served once and closed
    ++counts_.overflow_open;
    ++counts_.overflow_total;
  } else {
    e.idle_pos = idle_.insert(idle_.end(), a.id);
  }
  entries_.emplace(a.id, e);
  ++per_client_[client];
  ++counts_.accepted_total;
  return a;
}

void ConnectionTable::SetIdle(std::uint64_t id, bool idle) {
  std::lock_guard lock(mutex_);
  auto it = entries_.find(id);
  if (it == entries_.end() || it->second.overflow || it->second.idle == idle) return;
  it->second.idle = idle;
  if (idle)
    it->second.idle_pos = idle_.insert(idle_.end(), id);
  else
    idle_.erase(it->second.idle_pos);
}

void ConnectionTable::Remove(std::uint64_t id) {
  std::lock_guard lock(mutex_);
  auto it = entries_.find(id);
  if (it == entries_.end()) return;
  if (it->second.idle) idle_.erase(it->second.idle_pos);
  if (it->second.overflow) --counts_.overflow_open;
  if (auto c = per_client_.find(it->second.client); c != per_client_.end() && --c->second == 0)
    per_client_.erase(c);
  entries_.erase(it);
}

void ConnectionTable::CloseIdle() {
  std::lock_guard lock(mutex_);
  for (std::uint64_t id : idle_) {
    Entry& e = entries_.at(id);
    shutdown(e.fd, SHUT_RDWR);
    e.idle = false;
  }
  idle_.clear();
}

void ConnectionTable::CloseAll() {
  std::lock_guard lock(mutex_);
  for (auto& [id, e] : entries_) shutdown(e.fd, SHUT_RDWR);
}

ConnectionCounts ConnectionTable::Counts() {
  std::lock_guard lock(mutex_);
  ConnectionCounts c = counts_;
  c.open = entries_.size();
  return c;
}

}  // namespace mcb::serve
