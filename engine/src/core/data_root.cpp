#include "mcb/core/data_root.h"

#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <system_error>
#include <vector>

#include "mcb/core/file_read.h"
#include "mcb/core/printable.h"

namespace mcb {
namespace fs = std::filesystem;

namespace {

// A file every complete data root has; `data/` in the checkout counts only if it holds it.
constexpr const char* kProbeFile = "enmt482/rail/calibration.csv";

bool IsInside(const fs::path& dir, const fs::path& p) {
  auto d = dir.begin();
  auto q = p.begin();
  for (; d != dir.end(); ++d, ++q) {
    if (q == p.end() || *d != *q) return false;
  }
  return true;
}

}  // namespace

fs::path SourceDir() { return fs::path(MCB_SOURCE_DIR); }

DataRoot::DataRoot(fs::path dir) {
  std::error_code ec;
  fs::path canonical = fs::weakly_canonical(dir, ec);
  dir_ = ec ? dir : canonical;
}

Expected<DataRoot> DataRoot::Find(std::string_view flag) {
  auto existing_dir = [](const fs::path& p, const std::string& origin) -> Expected<DataRoot> {
    std::error_code ec;
    if (!fs::is_directory(p, ec))
      return InputError{origin, "data root '" + p.string() + "' is not a directory", "bad_data"};
    return DataRoot(p);
  };
  if (!flag.empty()) return existing_dir(fs::path(flag), "--data");
  if (const char* env = std::getenv("MCBENCH_DATA"); env != nullptr && *env != '\0')
    return existing_dir(fs::path(env), "$MCBENCH_DATA");
  std::error_code ec;
  const fs::path in_checkout = SourceDir() / "data";
  if (fs::exists(in_checkout / kProbeFile, ec)) return DataRoot(in_checkout);
  const fs::path shared = SourceDir().parent_path() / "shared" / "data";
  if (fs::is_directory(shared, ec)) return DataRoot(shared);
  return InputError{"data root",
                    "no data root found: pass --data DIR or set MCBENCH_DATA (looked in " +
                        in_checkout.string() + " and " + shared.string() + ")",
                    "bad_data"};
}

namespace {

// `rel` below the canonical directory `dir` with every symlink on the way resolved, dangling
// ones too (std::filesystem::weakly_canonical stops at the first missing component, so a link
// to a missing file outside would look inside). nullopt on a loop (more than 40 links).
std::optional<fs::path> ResolveLinks(const fs::path& dir, const fs::path& rel) {
  std::vector<fs::path> todo(rel.begin(), rel.end());
  std::reverse(todo.begin(), todo.end());  // a stack: next component at the back
  fs::path at = dir;
  int links = 0;
  while (!todo.empty()) {
    const fs::path part = todo.back();
    todo.pop_back();
    if (part.empty() || part == ".") continue;
    if (part == "..") {
      at = at.parent_path();
      continue;
    }
    const fs::path next = at / part;
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(next, ec))) {
      at = next;
      continue;
    }
    if (++links > 40) return std::nullopt;
    const fs::path target = fs::read_symlink(next, ec);
    if (ec) return std::nullopt;
    if (target.is_absolute()) at = "/";
    const fs::path tail = target.relative_path();
    std::vector<fs::path> parts(tail.begin(), tail.end());
    for (auto it = parts.rbegin(); it != parts.rend(); ++it) todo.push_back(*it);
  }
  return at;
}

// `file` under `dir` as a path relative to it, for messages: the root's absolute location is
// never shown. A file outside gives its file name only.
std::string RelativeTo(const fs::path& dir, const fs::path& file) {
  std::error_code ec;
  const fs::path rel = fs::relative(file, dir, ec);
  if (ec || rel.empty() || *rel.begin() == "..") return file.filename().string();
  return rel.generic_string();
}

}  // namespace

// Messages name the path as written and never the root's absolute location (a client of the
// service must not learn the server's layout), and a path outside the root is refused before
// anything is asked about the file, so the answer says nothing about files outside.
Expected<fs::path> DataRoot::ResolveFile(std::string_view relative, std::string_view where) const {
  const std::string w(where);
  const std::string rel(relative);
  if (rel.empty()) return InputError{w, "path is empty; expected a file relative to the data root"};
  if (rel.find('\0') != std::string::npos)
    return InputError{w, "path '" + Printable(rel) + "' contains a NUL byte"};
  const fs::path p(rel);
  if (p.is_absolute())
    return InputError{w, "path '" + Printable(rel) + "' is absolute; expected a path relative to the data root"};
  const std::optional<fs::path> full = ResolveLinks(dir_, p);
  if (!full || !IsInside(dir_, *full))
    return InputError{w, "path '" + Printable(rel) + "' leaves the data root"};
  std::error_code ec;
  if (!fs::exists(*full, ec))
    return InputError{w, "file '" + Printable(rel) + "' not found under the data root"};
  if (!fs::is_regular_file(*full, ec))
    return InputError{w, "path '" + Printable(rel) + "' is not a regular file"};
  return *full;
}

std::optional<InputError> DataRoot::VerifyAgainstManifest(const fs::path& file) const {
  const fs::path manifest_path = SourceDir() / "data" / "manifest.json";
  std::error_code exists_ec;
  if (!fs::exists(manifest_path, exists_ec)) return std::nullopt;  // no manifest: nothing to check
  const auto text = ReadFileBytes(manifest_path, manifest_path.string());
  if (!text.ok()) return text.error();
  const nlohmann::json manifest = nlohmann::json::parse(*text, nullptr, /*allow_exceptions=*/false);
  if (manifest.is_discarded() || !manifest.contains("files")) {
    return InputError{manifest_path.string(), "manifest is not valid JSON with a 'files' list",
                      "bad_data"};
  }
  std::error_code ec;
  const fs::path rel = fs::relative(file, dir_, ec);
  if (ec) return std::nullopt;
  for (const auto& entry : manifest["files"]) {
    if (entry.value("path", "") != rel.generic_string()) continue;
    const auto expected_size = entry.value("size", std::uint64_t{0});
    const auto size = fs::file_size(file, ec);
    if (ec || size != expected_size) {
      return InputError{RelativeTo(dir_, file),
                        "size " + std::to_string(size) + " bytes differs from the manifest's " +
                            std::to_string(expected_size) + " (data/manifest.json): wrong or " +
                            "corrupt copy of " + rel.generic_string(),
                        "bad_data"};
    }
    const auto sha = Sha256File(file);
    if (!sha) {
      return InputError{RelativeTo(dir_, file),
                        "cannot read the file to check it against data/manifest.json", "bad_data"};
    }
    if (*sha != entry.value("sha256", "")) {
      return InputError{RelativeTo(dir_, file),
                        "SHA-256 differs from the manifest's (data/manifest.json): wrong or "
                        "corrupt copy of " + rel.generic_string(),
                        "bad_data"};
    }
    return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace mcb
