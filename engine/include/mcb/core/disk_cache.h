#pragma once
// A directory of small files that outlive the process: products of input files that cost more
// to compute than to read back (the lab grid's alignment, robots/planar/grid_alignment_cache.h),
// shared by every CLI run and the service on the machine.
//
// Directory (DiskCache::Find): $MCBENCH_CACHE_DIR, else $XDG_CACHE_HOME/mcbench, else
// $HOME/.cache/mcbench; MCBENCH_CACHE_DIR=off turns the cache off (nothing is read or written).
// The service's worker processes inherit its environment, so they share its directory.
//
// An entry is stored under (kind, key): the file <dir>/<kind>/<SHA-256 of key>.entry holds a
// format line, the key itself, the payload's size and SHA-256, then the payload. A key must name
// its inputs completely, by content (hashes of what the computation reads, and a version of the
// algorithm), so that a changed input is a new key. Load() returns nothing for a missing entry,
// a corrupt one (truncated, altered, unreadable: size or checksum differ) and a stale one (the
// file holds another key or format), and the caller recomputes and stores again. Store() writes
// a temporary file and renames it into place, so concurrent writers and readers see a whole
// entry or none; it is best effort (an unwritable directory only means no caching).
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace mcb {

class DiskCache {
 public:
  DiskCache() = default;  // off
  explicit DiskCache(std::filesystem::path dir) : dir_(std::move(dir)) {}

  // The directory named by the environment (see above).
  static DiskCache Find();

  bool enabled() const { return !dir_.empty(); }
  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path EntryPath(std::string_view kind, std::string_view key) const;

  std::optional<std::string> Load(std::string_view kind, std::string_view key) const;
  // False when the entry could not be written (the cache is then just not used).
  bool Store(std::string_view kind, std::string_view key, std::string_view payload) const;

 private:
  std::filesystem::path dir_;  // empty: off
};

}  // namespace mcb
