#pragma once
// The data root: the directory recorded runs and maps are read from (DESIGN.md, "data root").
// Resolution order: --data DIR, else $MCBENCH_DATA, else data/ in the checkout if it holds the
// recorded files, else ../shared/data beside the checkout.
//
// Paths taken from specs or requests are relative to the root and never leave it: absolute
// paths, ".." escapes and symlinks pointing outside are rejected with an InputError.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "mcb/core/input_error.h"

namespace mcb {

class DataRoot {
 public:
  explicit DataRoot(std::filesystem::path dir);

  // flag: the --data value ("" when not given). Fails when the chosen directory does not exist.
  static Expected<DataRoot> Find(std::string_view flag);

  const std::filesystem::path& dir() const { return dir_; }

  // Resolves `relative` (as written in a spec) to an existing regular file inside the root.
  // `where` names the spec field for the error ("/scenario/source/run").
  Expected<std::filesystem::path> ResolveFile(std::string_view relative,
                                              std::string_view where) const;

  // Checks a resolved file against the project's data/manifest.json when the manifest lists it
  // (size, then SHA-256). Files the manifest does not list pass. The error names the file.
  std::optional<InputError> VerifyAgainstManifest(const std::filesystem::path& file) const;

 private:
  std::filesystem::path dir_;  // canonical
};

// The checkout the binary was built from (holds scenarios/ and data/manifest.json).
std::filesystem::path SourceDir();

// Lowercase hex SHA-256 of a file's bytes, or nullopt when it cannot be read.
std::optional<std::string> Sha256File(const std::filesystem::path& file);
std::string Sha256Hex(std::string_view bytes);

}  // namespace mcb
