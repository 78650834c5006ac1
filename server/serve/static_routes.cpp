#include "serve/static_routes.h"

#include <cctype>
#include <optional>
#include <system_error>

#include "mcb/core/file_read.h"

namespace mcb::serve {
namespace {

using httplib::Request;
using httplib::Response;
using Captures = std::vector<std::string>;

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::optional<std::string> ReadWhole(const std::filesystem::path& file) {
  auto bytes = ReadFileBytes(file, file.filename().string());
  if (!bytes.ok()) return std::nullopt;
  return std::move(*bytes);
}

void MissingPage(Response& res, const std::filesystem::path& index) {
  res.status = 404;
  res.set_header("Cache-Control", "no-cache");
  res.set_content(
      "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>mcbench: no dashboard"
      "</title></head><body><h1>The dashboard is not installed</h1><p>This server looks for its "
      "page at <code>" + index.string() + "</code>, which does not exist. Build it with "
      "<code>make build</code> (or <code>cmake --build build/release --target mcbench</code> "
      "after <code>scripts/install-deps.sh</code>), which copies <code>web/</code> and the "
      "vendored Vega scripts beside the binary, or start the server with <code>--web-dir DIR"
      "</code>. The API under <code>/v1</code> works without it.</p></body></html>",
      "text/html; charset=utf-8");
}

void ServeFile(Response& res, const std::filesystem::path& dir, const std::string& name,
               const std::string& cache_control) {
  if (!IsSafeFileName(name)) {
    SetError(res, 404, "not_found", "no static file \"" + name + "\"");
    return;
  }
  auto body = ReadWhole(dir / name);
  if (!body) {
    SetError(res, 404, "not_found", "no static file \"" + name + "\" in " + dir.string());
    return;
  }
  res.status = 200;
  res.set_header("Cache-Control", cache_control);
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_content(std::move(*body), ContentTypeOf(name));
}

}  // namespace

std::filesystem::path DefaultWebDir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "web";
  return exe.parent_path() / "web";
}

bool IsSafeFileName(const std::string& name) {
  if (name.empty() || name.size() > 200 || name[0] == '.') return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) return false;
  return true;
}

std::string ContentTypeOf(const std::string& name) {
  static const std::pair<const char*, const char*> kTypes[] = {
      {".html", "text/html; charset=utf-8"},        {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},   {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},                {".map", "application/json"},
      {".svg", "image/svg+xml"},                    {".png", "image/png"},
      {".ico", "image/x-icon"},                     {".txt", "text/plain; charset=utf-8"},
      {".woff2", "font/woff2"}};
  for (const auto& [ext, type] : kTypes)
    if (EndsWith(name, ext)) return type;
  return "application/octet-stream";
}

void AddStaticRoutes(Router& router, const std::filesystem::path& web_dir) {
  const std::filesystem::path index = web_dir / "index.html";
  auto page = [index](const Request&, Response& res, const Captures&) {
    auto body = ReadWhole(index);
    if (!body) return MissingPage(res, index);
    res.status = 200;
    res.set_header("Cache-Control", "no-cache");
    res.set_content(std::move(*body), "text/html; charset=utf-8");
  };
  for (const char* pattern : {"/", "/submit", "/jobs/{id}", "/jobs/{id}/points/{p}/trials/{k}", "/compare"})
    router.Add("GET", pattern, false, page);
  router.Add("GET", "/static/{file}", false, [web_dir](const Request&, Response& res, const Captures& c) {
    ServeFile(res, web_dir, c[0], "no-cache");
  });
  router.Add("GET", "/static/vendor/{file}", false,
             [web_dir](const Request&, Response& res, const Captures& c) {
               ServeFile(res, web_dir / "vendor", c[0], "public, max-age=86400");
             });
}

}  // namespace mcb::serve
