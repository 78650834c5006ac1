#pragma once
// Errors found inside data files, as the spec reports them (DESIGN.md: errors name the field).
#include <string_view>

#include "mcb/core/input_error.h"

namespace mcb {

// An error found inside a data file ("beacons.csv:7: ...", where = "beacons.csv:7") reported at
// the pointer of the spec field that named the file, with the file and line moved to the front
// of the message ("/scenario/source/beacons": "beacons.csv:7: ..."). An error whose `where` is
// already a JSON pointer (starts with '/') is returned unchanged.
InputError AtFieldNamingFile(InputError e, std::string_view pointer);

}  // namespace mcb
