#pragma once
// Philox4x64-10 (Salmon et al., "Parallel random numbers: as easy as 1, 2, 3", SC'11; constants
// and round function from Random123) over runs of consecutive counters, in the three variants of
// simd_dispatch.h: the baseline one block after another with 64 x 64 -> 128-bit products (the
// AVX2 variant is the same loop: see philox_blocks.cpp), and the AVX-512 one 8 blocks per
// vector, one block per 64-bit lane, four vectors interleaved, the products' high halves
// assembled from 32 x 32 -> 64-bit multiplies (vpmuludq) and the low halves by vpmullq.
// Integer arithmetic only, so every variant gives the same words;
// tests/engine/core/philox_blocks_test.cpp compares them.
#include <cstddef>
#include <cstdint>

namespace mcb::philox {

inline constexpr std::uint64_t kM0 = 0xD2E7470EE14C6C93ULL;
inline constexpr std::uint64_t kM1 = 0xCA5A826395121157ULL;
inline constexpr std::uint64_t kW0 = 0x9E3779B97F4A7C15ULL;  // golden ratio
inline constexpr std::uint64_t kW1 = 0xBB67AE8584CAA73BULL;  // sqrt(3) - 1

// One block: counter (c0, c1, c2, c3) under key (k0, k1) into out[0..4). Scalars in and out,
// inlined into its callers: the block then stays in registers (passing the counter as a
// std::array by value through the stack made a block ~3x slower).
[[gnu::always_inline]] inline void Block(std::uint64_t c0, std::uint64_t c1, std::uint64_t c2,
                                         std::uint64_t c3, std::uint64_t k0, std::uint64_t k1,
                                         std::uint64_t* out) {
  __extension__ typedef unsigned __int128 U128;  // GCC/Clang 128-bit product
  for (int round = 0; round < 10; ++round) {
    const U128 p0 = static_cast<U128>(kM0) * c0;
    const U128 p1 = static_cast<U128>(kM1) * c2;
    const auto hi0 = static_cast<std::uint64_t>(p0 >> 64), lo0 = static_cast<std::uint64_t>(p0);
    const auto hi1 = static_cast<std::uint64_t>(p1 >> 64), lo1 = static_cast<std::uint64_t>(p1);
    c0 = hi1 ^ c1 ^ k0;
    c1 = lo1;
    c2 = hi0 ^ c3 ^ k1;
    c3 = lo0;
    k0 += kW0;
    k1 += kW1;
  }
  out[0] = c0;
  out[1] = c1;
  out[2] = c2;
  out[3] = c3;
}

}  // namespace mcb::philox

namespace mcb::simd {

// Blocks j = 0..count) of counters (c0 + j, c1, c2, c3) under key (k0, k1), block j into
// out[4 j .. 4 j + 4). Precondition: c0 + count does not wrap (c0 <= 2^64 - 1 - count).
void PhiloxBlocksBaseline(std::uint64_t c0, std::uint64_t c1, std::uint64_t c2, std::uint64_t c3,
                          std::uint64_t k0, std::uint64_t k1, std::uint64_t* out,
                          std::size_t count);
void PhiloxBlocksAvx2(std::uint64_t c0, std::uint64_t c1, std::uint64_t c2, std::uint64_t c3,
                      std::uint64_t k0, std::uint64_t k1, std::uint64_t* out, std::size_t count);
void PhiloxBlocksAvx512(std::uint64_t c0, std::uint64_t c1, std::uint64_t c2, std::uint64_t c3,
                        std::uint64_t k0, std::uint64_t k1, std::uint64_t* out, std::size_t count);

}  // namespace mcb::simd
