#pragma once
// Parses JSON text that is user input, turning every nlohmann exception of parsing into an
// InputError: a syntax error at "line L, column C" (code malformed_json); a number outside the
// range of a double (1e309: nlohmann's out_of_range 406) at the JSON pointer of the value that
// holds it ("/trials"), found by a SAX pass that tracks the path. Private to the engine.
#include <nlohmann/json.hpp>
#include <string_view>

#include "mcb/core/input_error.h"

namespace mcb {

Expected<nlohmann::json> ParseUserJson(std::string_view text);

// The JSON pointer of the value being read where parsing `text` stops with an error ("" for
// the root, or when the text parses).
std::string PointerOfParseFailure(std::string_view text);

}  // namespace mcb
