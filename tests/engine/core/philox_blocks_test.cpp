// Philox4x64-10 in vector lanes (engine/src/core/philox_blocks.h): the AVX2 (4 blocks at a time)
// and AVX-512 (8 at a time) variants give the words of the scalar block function for every
// block, for runs of 0 to 40 blocks (whole vectors and tails), random keys and counters, and
// counters whose low word crosses 2^32 (where the 32-bit partial products change) or runs up
// to 2^64 - 2; the stream's FillU64 gives what NextU64 gives through the vector path.
#include "core/philox_blocks.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <vector>

#include "core/simd_dispatch.h"
#include "mcb/core/random.h"

namespace mcb {
namespace {

#if MCB_HAVE_AVX2_VARIANTS
#define MCB_CPU_HAS(isa) __builtin_cpu_supports(isa)
#else
#define MCB_CPU_HAS(isa) false
#endif

using BlocksFn = decltype(simd::PhiloxBlocksBaseline);

void ExpectAgrees(BlocksFn* fn, std::uint64_t c0, std::uint64_t c1, std::uint64_t c2,
                  std::uint64_t c3, std::uint64_t k0, std::uint64_t k1, std::size_t count) {
  std::vector<std::uint64_t> want(4 * count + 4, 0xABCDEF), got(4 * count + 4, 0xABCDEF);
  for (std::size_t j = 0; j < count; ++j) philox::Block(c0 + j, c1, c2, c3, k0, k1, &want[4 * j]);
  fn(c0, c1, c2, c3, k0, k1, got.data(), count);
  ASSERT_EQ(want, got) << "count " << count << " c0 " << c0;  // nothing beyond the run written
}

TEST(PhiloxBlocks, EveryVariantGivesTheScalarBlocks) {
  std::vector<BlocksFn*> variants{simd::PhiloxBlocksBaseline};
  if (MCB_CPU_HAS("avx2")) variants.push_back(simd::PhiloxBlocksAvx2);
  if (MCB_CPU_HAS("avx512f") && MCB_CPU_HAS("avx512dq") && MCB_CPU_HAS("avx512vl") &&
      MCB_CPU_HAS("avx512bw"))
    variants.push_back(simd::PhiloxBlocksAvx512);
  EXPECT_EQ(variants.size(), 3u) << "this CPU lacks AVX2 or AVX-512: fewer variants compared";
  Rng rng(StreamKey{3, 0, 98, 0});
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  for (BlocksFn* fn : variants) {
    for (std::size_t count = 0; count <= 40; ++count) {
      const std::uint64_t k0 = rng.NextU64(), k1 = rng.NextU64();
      ExpectAgrees(fn, rng.NextU64() >> 1, rng.NextU64(), rng.NextU64(), rng.NextU64(), k0, k1,
                   count);
      ExpectAgrees(fn, 0xFFFFFFFFULL - count / 2, 0, 2, 0, k0, k1, count);
      ExpectAgrees(fn, kMax - count, 7, 1, 5, k0, k1, count);
      ExpectAgrees(fn, 0, 0, 0, 0, 0, 0, count);
    }
  }
}

TEST(PhiloxBlocks, BulkFillEqualsWordByWordThroughTheActiveVariant) {
  for (const std::size_t n : {1u, 3u, 4u, 33u, 256u, 1001u}) {
    Rng a(StreamKey{4, n, 2, 0}), b(StreamKey{4, n, 2, 0});
    a.NextU64();  // start mid-block
    b.NextU64();
    std::vector<std::uint64_t> bulk(n);
    a.FillU64(bulk.data(), n);
    for (std::size_t i = 0; i < n; ++i)
      ASSERT_EQ(bulk[i], b.NextU64()) << simd::LevelName(simd::ActiveLevel()) << " " << i;
    EXPECT_EQ(a.NextU64(), b.NextU64());  // and the streams continue alike
  }
}

}  // namespace
}  // namespace mcb
