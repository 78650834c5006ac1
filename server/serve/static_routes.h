#pragma once
// The dashboard's page and static files (docs/dashboard-contract.md), registered on a Router
// without a token (they hold no data; every /v1 route still needs it):
//   GET /, /submit, /jobs/{id}, /jobs/{id}/points/{p}/trials/{k}, /compare
//        -> web/index.html (the page routes itself on location.pathname)
//   GET /static/{file}, /static/vendor/{file} -> web/{file}, web/vendor/{file}
// File names are one segment of [A-Za-z0-9._-] not starting with '.', so no path leaves the
// web dir. A web dir without index.html is not fatal: the page routes answer 404 with a page
// naming the missing path and how to build it.
#include <filesystem>
#include <string>

#include "serve/router.h"

namespace mcb::serve {

// <dir of /proc/self/exe>/web, or "web" when the executable's path cannot be read.
std::filesystem::path DefaultWebDir();

void AddStaticRoutes(Router& router, const std::filesystem::path& web_dir);

// "text/javascript; charset=utf-8" for "app.js", ...; "application/octet-stream" when unknown.
std::string ContentTypeOf(const std::string& file_name);
// One segment of [A-Za-z0-9._-], not starting with '.'.
bool IsSafeFileName(const std::string& name);

}  // namespace mcb::serve
