#pragma once
// Structured logs: one JSON object per line on a stream (stderr for `mcbench serve`), e.g.
//   {"ts":"2026-12-13T06:04:14.123Z","event":"request","method":"GET","path":"/v1/health",
//    "status":200,"ms":0.21}
//   {"ts":...,"event":"job","id":"j3f...","from":"queued","to":"running","trials_done":0}
// Lines from concurrent threads never interleave.
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>

namespace mcb::serve {

// Unix time in milliseconds (UTC) and its ISO 8601 form "YYYY-MM-DDTHH:MM:SS.mmmZ".
std::int64_t NowMs();
std::string IsoTime(std::int64_t unix_ms);

class EventLog {
 public:
  explicit EventLog(std::FILE* out) : out_(out) {}  // out may be null: logging disabled
  // Writes {"ts": now, "event": event, ...fields}; `fields` must be an object.
  void Write(const std::string& event, const nlohmann::ordered_json& fields);

 private:
  std::mutex mutex_;
  std::FILE* out_;
};

}  // namespace mcb::serve
