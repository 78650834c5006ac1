#pragma once
// Path routing for the HTTP API on top of cpp-httplib: patterns of literal segments and
// "{name}" captures (any name: "{id}", "{file}"), matched segment by segment. A path no route knows is 404; a known path with
// another method is 405 with an Allow header; routes marked `auth` need
// "Authorization: Bearer <token>" when a token is configured (401 otherwise). Every response
// body of an error is {"error": {...}} (json_codec.h). Each dispatched response carries a
// Server-Timing header with the handler's duration, which the request logger reads.
#include <httplib.h>

#include <functional>
#include <string>
#include <vector>

namespace mcb::serve {

using RouteHandler = std::function<void(const httplib::Request&, httplib::Response&,
                                        const std::vector<std::string>& captures)>;

class Router {
 public:
  explicit Router(std::string token) : token_(std::move(token)) {}
  void Add(std::string method, std::string pattern, bool auth, RouteHandler handler);
  // Serves every method and path of `server` through Dispatch().
  void Install(httplib::Server& server);
  void Dispatch(const httplib::Request& req, httplib::Response& res) const;
  // The pattern a path matches ("/v1/jobs/{id}"), or "unmatched": a bounded metric label.
  std::string PatternOf(const std::string& path) const;
  // The methods routed for `path`, as an Allow header value ("POST, GET"); empty when none.
  std::string AllowedMethods(const std::string& path) const;

 private:
  struct Route {
    std::string method;
    std::string pattern;
    std::vector<std::string> segments;
    bool auth = false;
    RouteHandler handler;
  };
  static std::vector<std::string> Split(const std::string& path);
  static bool Match(const Route& r, const std::vector<std::string>& segments,
                    std::vector<std::string>* captures);
  bool Authorized(const httplib::Request& req) const;

  std::string token_;
  std::vector<Route> routes_;
};

// Sets a JSON error response (status, {"error": {code, message, field}}).
void SetError(httplib::Response& res, int status, const std::string& code,
              const std::string& message, const std::string& field = "");
void SetJson(httplib::Response& res, int status, const std::string& body);

}  // namespace mcb::serve
