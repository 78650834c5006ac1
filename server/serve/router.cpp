#include "serve/router.h"

#include <chrono>
#include <cstdio>

#include "serve/json_codec.h"

namespace mcb::serve {
namespace {

// Compares without an early exit, so the time taken does not reveal the matching prefix.
bool ConstantTimeEqual(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < a.size(); ++i)
    diff |= static_cast<unsigned char>(a[i] ^ (i < b.size() ? b[i] : 0));
  return diff == 0;
}

}  // namespace

void SetJson(httplib::Response& res, int status, const std::string& body) {
  res.status = status;
  res.set_content(body, "application/json");
}

void SetError(httplib::Response& res, int status, const std::string& code,
              const std::string& message, const std::string& field) {
  HttpError e{status, code, message, std::nullopt};
  if (!field.empty()) e.field = field;
  SetJson(res, status, ErrorBody(e));
}

void Router::Add(std::string method, std::string pattern, bool auth, RouteHandler handler) {
  Route r{std::move(method), pattern, Split(pattern), auth, std::move(handler)};
  routes_.push_back(std::move(r));
}

std::vector<std::string> Router::Split(const std::string& path) {
  std::vector<std::string> out;
  std::size_t start = 1;  // paths start with '/'
  while (start <= path.size()) {
    const std::size_t end = path.find('/', start);
    out.push_back(path.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

bool Router::Match(const Route& r, const std::vector<std::string>& segments,
                   std::vector<std::string>* captures) {
  if (r.segments.size() != segments.size()) return false;
  captures->clear();
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (r.segments[i].size() > 2 && r.segments[i].front() == '{' && r.segments[i].back() == '}') {
      if (segments[i].empty()) return false;
      captures->push_back(segments[i]);
    } else if (r.segments[i] != segments[i]) {
      return false;
    }
  }
  return true;
}

std::string Router::PatternOf(const std::string& path) const {
  const auto segments = Split(path);
  std::vector<std::string> captures;
  for (const Route& r : routes_)
    if (Match(r, segments, &captures)) return r.pattern;
  return "unmatched";
}

bool Router::Authorized(const httplib::Request& req) const {
  if (token_.empty()) return true;
  const std::string header = req.get_header_value("Authorization");
  const std::string prefix = "Bearer ";
  if (header.size() <= prefix.size() || header.compare(0, prefix.size(), prefix) != 0) return false;
  return ConstantTimeEqual(header.substr(prefix.size()), token_);
}

void Router::Dispatch(const httplib::Request& req, httplib::Response& res) const {
  const auto start = std::chrono::steady_clock::now();
  const auto segments = Split(req.path);
  std::vector<std::string> captures;
  std::string allow;
  const Route* found = nullptr;
  for (const Route& r : routes_) {
    if (!Match(r, segments, &captures)) continue;
    const bool same = r.method == req.method || (req.method == "HEAD" && r.method == "GET");
    if (same) {
      found = &r;
      break;
    }
    allow += (allow.empty() ? "" : ", ") + r.method;
  }
  if (found == nullptr && allow.empty()) {
    SetError(res, 404, "not_found", "no route for " + req.method + " " + req.path);
  } else if (found == nullptr) {
    res.set_header("Allow", allow);
    SetError(res, 405, "method_not_allowed",
             req.method + " is not allowed on " + req.path + "; allowed: " + allow);
  } else if (found->auth && !Authorized(req)) {
    res.set_header("WWW-Authenticate", "Bearer");
    SetError(res, 401, "unauthorized",
             "this server needs the header \"Authorization: Bearer <token>\" with its token");
  } else {
    Match(*found, segments, &captures);
    found->handler(req, res, captures);
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  char timing[48];
  std::snprintf(timing, sizeof timing, "app;dur=%.3f", ms);
  res.set_header("Server-Timing", timing);
}

std::string Router::AllowedMethods(const std::string& path) const {
  const auto segments = Split(path);
  std::vector<std::string> captures;
  std::string allow;
  for (const Route& r : routes_)
    if (Match(r, segments, &captures)) allow += (allow.empty() ? "" : ", ") + r.method;
  return allow;
}

void Router::Install(httplib::Server& server) {
  auto handler = [this](const httplib::Request& req, httplib::Response& res) { Dispatch(req, res); };
  server.Get(".*", handler);
  server.Post(".*", handler);
  server.Put(".*", handler);
  server.Patch(".*", handler);
  server.Delete(".*", handler);
  server.Options(".*", handler);
}

}  // namespace mcb::serve
