#include "serve/event_log.h"

#include <chrono>
#include <ctime>

namespace mcb::serve {

std::int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string IsoTime(std::int64_t unix_ms) {
  const std::time_t seconds = static_cast<std::time_t>(unix_ms / 1000);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buf[40];
  const std::size_t n = std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &utc);
  std::snprintf(buf + n, sizeof buf - n, ".%03dZ", static_cast<int>(unix_ms % 1000));
  return buf;
}

void EventLog::Write(const std::string& event, const nlohmann::ordered_json& fields) {
  if (out_ == nullptr) return;
  nlohmann::ordered_json line = {{"ts", IsoTime(NowMs())}, {"event", event}};
  for (const auto& [key, value] : fields.items()) line[key] = value;
  const std::string text =
      line.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
  std::lock_guard lock(mutex_);
  std::fputs(text.c_str(), out_);
  std::fflush(out_);
}

}  // namespace mcb::serve
