#pragma once
// A minimal PNG encoder for 8-bit greyscale images (the lab map for the browser, which cannot
// show PGM): PNG 1.2 (RFC 2083), one IDAT chunk compressed with zlib (Debian's zlib1g).
#include <cstdint>
#include <string>
#include <vector>

namespace mcb::serve {

// `pixels`: width * height bytes, row-major, row 0 at the top. Precondition: sizes agree.
std::string EncodeGreyPng(int width, int height, const std::vector<std::uint8_t>& pixels);

}  // namespace mcb::serve
