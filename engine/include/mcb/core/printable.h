#pragma once
// Text from users (spec strings, file contents, paths) made safe to print on one line: every
// control character (C0, DEL, the C1 range U+0080..U+009F) and every byte that is not valid
// UTF-8 is written as an escape ("\n", "\t", "\x1b", "\u009b"), so an error line stays one line
// and cannot carry terminal escape sequences. Printable text, valid UTF-8 included, passes
// unchanged; the result never contains a control character, so applying it twice is harmless.
#include <string>
#include <string_view>

namespace mcb {

std::string Printable(std::string_view text);

}  // namespace mcb
