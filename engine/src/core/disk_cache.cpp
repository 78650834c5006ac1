#include "mcb/core/disk_cache.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <system_error>
#include <thread>

#include "mcb/core/data_root.h"

namespace mcb {
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kFormat = "mcbench-cache-entry 1";

std::string Header(std::string_view key, std::string_view payload) {
  std::string h(kFormat);
  h += "\nkey ";
  h += key;
  h += "\nsize " + std::to_string(payload.size()) + "\nsha256 " + Sha256Hex(payload) + "\n";
  return h;
}

}  // namespace

DiskCache DiskCache::Find() {
  if (const char* env = std::getenv("MCBENCH_CACHE_DIR"); env != nullptr && *env != '\0')
    return std::string_view(env) == "off" ? DiskCache() : DiskCache(fs::path(env));
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0')
    return DiskCache(fs::path(xdg) / "mcbench");
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0')
    return DiskCache(fs::path(home) / ".cache" / "mcbench");
  return DiskCache();
}

fs::path DiskCache::EntryPath(std::string_view kind, std::string_view key) const {
  return dir_ / std::string(kind) / (Sha256Hex(key) + ".entry");
}

std::optional<std::string> DiskCache::Load(std::string_view kind, std::string_view key) const {
  if (!enabled()) return std::nullopt;
  std::ifstream in(EntryPath(kind, key), std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream all;
  all << in.rdbuf();
  const std::string text = std::move(all).str();
  // The header names the key and the payload's size; the size gives where the payload starts.
  const std::string prefix = std::string(kFormat) + "\nkey " + std::string(key) + "\nsize ";
  if (text.compare(0, prefix.size(), prefix) != 0) return std::nullopt;  // other key or format
  std::size_t pos = prefix.size();
  std::size_t size = 0, digits = 0;
  for (; pos < text.size() && text[pos] >= '0' && text[pos] <= '9' && digits < 19; ++pos, ++digits)
    size = size * 10 + static_cast<std::size_t>(text[pos] - '0');
  if (digits == 0 || size > text.size()) return std::nullopt;
  std::string payload = text.substr(text.size() - size);
  if (text != Header(key, payload) + payload) return std::nullopt;  // truncated or altered
  return payload;
}

bool DiskCache::Store(std::string_view kind, std::string_view key, std::string_view payload) const {
  if (!enabled()) return false;
  const fs::path path = EntryPath(kind, key);
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec) return false;
  // A writer (process, thread) at a time owns its temporary name.
  const fs::path tmp = path.string() + ".tmp." + std::to_string(::getpid()) + "." +
                       std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return false;
    const std::string header = Header(key, payload);
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
    out.write(payload.data(), static_cast<std::streamsize>(payload.size()));
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      return false;
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return false;
  }
  return true;
}

}  // namespace mcb
