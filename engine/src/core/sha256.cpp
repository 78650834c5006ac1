// SHA-256 (FIPS 180-4, section 6.2), used to check recorded data against data/manifest.json and
// to key the on-disk cache; the block compression is core/sha256_blocks.h (SHA-NI when the CPU has it).
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>

#include "core/sha256_blocks.h"
#include "mcb/core/data_root.h"

namespace mcb {
namespace {

class Sha256 {
 public:
  void Update(const unsigned char* data, std::size_t n) {
    total_bytes_ += n;
    if (fill_ > 0) {  // complete the partial block first
      const std::size_t take = std::min(n, 64 - fill_);
      std::memcpy(block_.data() + fill_, data, take);
      fill_ += take;
      data += take;
      n -= take;
      if (fill_ < 64) return;
      sha256::Compress(h_.data(), block_.data(), 1);
      fill_ = 0;
    }
    const std::size_t whole = n / 64;  // straight from the input
    if (whole > 0) sha256::Compress(h_.data(), data, whole);
    data += 64 * whole;
    n -= 64 * whole;
    if (n > 0) std::memcpy(block_.data(), data, n);
    fill_ = n;
  }
  std::string HexDigest() {
    const std::uint64_t bits = total_bytes_ * 8;
    const unsigned char pad = 0x80;
    Update(&pad, 1);
    const unsigned char zero = 0;
    while (fill_ != 56) Update(&zero, 1);
    unsigned char len[8];
    for (int i = 0; i < 8; ++i) len[i] = static_cast<unsigned char>(bits >> (56 - 8 * i));
    Update(len, 8);
    static constexpr char kHex[] = "0123456789abcdef";
    std::string out;
    for (std::uint32_t word : h_)
      for (int shift = 28; shift >= 0; shift -= 4) out += kHex[(word >> shift) & 0xf];
    return out;
  }

 private:
  std::array<std::uint32_t, 8> h_ = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                     0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  std::array<unsigned char, 64> block_{};
  std::size_t fill_ = 0;
  std::uint64_t total_bytes_ = 0;
};

}  // namespace

std::string Sha256Hex(std::string_view bytes) {
  Sha256 s;
  s.Update(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
  return s.HexDigest();
}

std::optional<std::string> Sha256File(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  Sha256 s;
  std::array<char, 1 << 16> buf;
  while (in) {
    in.read(buf.data(), buf.size());
    s.Update(reinterpret_cast<const unsigned char*>(buf.data()),
             static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) return std::nullopt;  // a read failed part way: no digest of a prefix
  return s.HexDigest();
}

}  // namespace mcb
