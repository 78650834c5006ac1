#include "serve/worker_protocol.h"

#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <charconv>

namespace mcb::serve {
namespace {

std::optional<std::uint64_t> ParseCount(std::string_view text) {
  std::uint64_t v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return v;
}

}  // namespace

void WorkerReporter::WriteAll(std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = write(fd_, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
}

void WorkerReporter::Started(std::uint64_t trials_total, std::uint64_t trials_reused) {
  std::lock_guard lock(mutex_);
  WriteAll("S " + std::to_string(trials_total) + " " + std::to_string(trials_reused) + "\n");
}

void WorkerReporter::Progress(std::uint64_t trials_done) {
  std::lock_guard lock(mutex_);
  WriteAll("P " + std::to_string(trials_done) + "\n");
}

void WorkerReporter::Error(std::string_view message) {
  std::string line(message);
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  std::lock_guard lock(mutex_);
  WriteAll("E " + line + "\n");
}

void WorkerReporter::Result(const std::string& result_json, const std::string& trials_csv) {
  std::lock_guard lock(mutex_);
  WriteAll("R " + std::to_string(result_json.size()) + "\n");
  WriteAll(result_json);
  WriteAll("C " + std::to_string(trials_csv.size()) + "\n");
  WriteAll(trials_csv);
}

bool WorkerReportParser::Feed(std::string_view bytes) {
  if (broken_) return false;
  buffer_.append(bytes);
  while (!broken_ && ParseOne()) {
  }
  return !broken_;
}

bool WorkerReportParser::ParseOne() {
  const auto eol = buffer_.find('\n');
  if (eol == std::string::npos) return false;
  const std::string_view line(buffer_.data(), eol);
  if (line.size() < 2 || line[1] != ' ') {
    broken_ = true;
    return false;
  }
  const char tag = line[0];
  const std::string_view args = line.substr(2);
  std::size_t consumed = eol + 1;
  if (tag == 'S') {
    const auto space = args.find(' ');
    auto total = ParseCount(args.substr(0, space));
    auto reused = space == std::string_view::npos ? std::nullopt : ParseCount(args.substr(space + 1));
    if (!total || !reused) {
      broken_ = true;
      return false;
    }
    report_.started = true;
    report_.trials_total = *total;
    report_.trials_reused = *reused;
    report_.trials_done = std::max(report_.trials_done, *reused);
  } else if (tag == 'P') {
    auto done = ParseCount(args);
    if (!done) {
      broken_ = true;
      return false;
    }
    report_.trials_done = std::max(report_.trials_done, *done);
  } else if (tag == 'E') {
    report_.error = std::string(args);
  } else if (tag == 'R' || tag == 'C') {
    auto bytes = ParseCount(args);
    if (!bytes) {
      broken_ = true;
      return false;
    }
    if (buffer_.size() - consumed < *bytes) return false;  // payload still arriving
    std::string payload = buffer_.substr(consumed, *bytes);
    consumed += *bytes;
    (tag == 'R' ? report_.result_json : report_.trials_csv) = std::move(payload);
  } else {
    broken_ = true;
    return false;
  }
  buffer_.erase(0, consumed);
  return true;
}

}  // namespace mcb::serve
