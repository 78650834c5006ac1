#pragma once
// Reading a whole input file (recorded data, maps, models files, results, specs) so that every
// failure is an error naming the file, never a short or empty read that the parser would then
// report as something else ("no rows", "not JSON") or, worse, accept: a file that cannot be
// opened, one that opens and then fails while being read (a directory, EIO from a failing
// disk or from /proc/self/mem) and, for data files, a path that is not a regular file (a FIFO
// is refused at once, never waited on). A file cut short before it was read (a truncated
// copy) reads whole; its parser reports where the text stops making sense.
#include <filesystem>
#include <string>

#include "mcb/core/input_error.h"

namespace mcb {

// What ReadFileBytes does with a path that is not a regular file.
enum class NonRegularFile {
  kRefuse,  // data files: a FIFO, device or socket is an error (opened without blocking)
  kRead,    // a spec or result named on the command line: `mcbench run <(jq ... spec.json)`
};

// The file's bytes, or an InputError whose `where` is `display_name` (what the user knows the
// file as; never a path the caller does not want shown) and whose message gives the system's
// reason, e.g. "cannot read the file: Is a directory". The error's code is "bad_data".
Expected<std::string> ReadFileBytes(const std::filesystem::path& file, const std::string& display_name,
                                    NonRegularFile non_regular = NonRegularFile::kRefuse);

}  // namespace mcb
