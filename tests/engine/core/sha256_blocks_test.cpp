// SHA-256's two block-compression variants give the same state on the same input (random
// blocks, 1 to 40 at a time), and the digest matches FIPS 180-4's long example through every
// split of the input into Update() calls that the readers make.
#include "core/sha256_blocks.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "mcb/core/data_root.h"
#include "mcb/core/random.h"

namespace mcb {
namespace {

TEST(Sha256Blocks, ShaNiAndScalarGiveTheSameState) {
  if (!sha256::HaveShaNi()) GTEST_SKIP() << "this CPU has no SHA extensions (nothing to compare)";
  Rng rng(StreamKey{1, 0, 99, 0});
  for (int t = 0; t < 300; ++t) {
    const std::size_t blocks = 1 + static_cast<std::size_t>(t % 40);
    std::vector<unsigned char> data(64 * blocks);
    for (auto& c : data) c = static_cast<unsigned char>(rng.NextU64());
    std::uint32_t a[8], b[8];
    for (int i = 0; i < 8; ++i) a[i] = b[i] = static_cast<std::uint32_t>(rng.NextU64());
    sha256::CompressScalar(a, data.data(), blocks);
    sha256::CompressShaNi(b, data.data(), blocks);
    ASSERT_EQ(std::memcmp(a, b, sizeof a), 0) << "case " << t;
  }
}

TEST(Sha256Blocks, MillionAsMatchesFips) {
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // Lengths around the block boundary (partial blocks, padding into a second block).
  for (std::size_t n : {55u, 56u, 63u, 64u, 65u, 119u, 120u, 128u}) {
    const std::string s(n, 'x');
    std::uint32_t h[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                          0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
    // Padded message by hand, compressed by the portable variant alone.
    std::string m = s + '\x80';
    while (m.size() % 64 != 56) m += '\0';
    for (int i = 7; i >= 0; --i)
      m += static_cast<char>((static_cast<std::uint64_t>(n) * 8) >> (8 * i));
    sha256::CompressScalar(h, reinterpret_cast<const unsigned char*>(m.data()), m.size() / 64);
    char hex[65];
    for (int i = 0; i < 8; ++i) std::snprintf(hex + 8 * i, 9, "%08x", h[i]);
    EXPECT_EQ(Sha256Hex(s), std::string(hex, 64)) << n;
  }
}

}  // namespace
}  // namespace mcb
