// Philox4x64-10 streams: the block function in core/philox_blocks.h (constants and round function
// from Random123, Salmon et al., SC'11, Table 2).
#include "mcb/core/random.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "core/philox_blocks.h"
#include "core/simd_dispatch.h"

namespace mcb {
namespace {

__extension__ typedef unsigned __int128 U128;  // GCC/Clang 128-bit product

constexpr double kTwoPow53Inv = 1.0 / 9007199254740992.0;

}  // namespace

std::array<std::uint64_t, 4> Philox4x64(std::array<std::uint64_t, 4> c,
                                        std::array<std::uint64_t, 2> k) {
  std::array<std::uint64_t, 4> out;
  philox::Block(c[0], c[1], c[2], c[3], k[0], k[1], out.data());
  return out;
}

Rng::Rng(const StreamKey& key)
    : key_{key.seed, key.trial},
      counter_{0, 0, key.purpose, key.substream} {}

void Rng::Refill() {
  philox::Block(counter_[0], counter_[1], counter_[2], counter_[3], key_[0], key_[1],
                block_.data());
  if (++counter_[0] == 0) ++counter_[1];
  next_ = 0;
}

void Rng::FillU64(std::uint64_t* out, std::size_t n) {
  std::size_t k = 0;
  while (k < n && next_ < 4) out[k++] = block_[static_cast<std::size_t>(next_++)];
  // Whole blocks: the counter sequence of Refill(), written in place, several blocks at a time
  // in vector lanes (philox_blocks.h) where counter_[0] does not wrap on the way.
  const std::size_t blocks = (n - k) / 4;
  if (blocks > 0 && counter_[0] <= std::numeric_limits<std::uint64_t>::max() - blocks) {
    simd::Dispatch(simd::PhiloxBlocksBaseline, simd::PhiloxBlocksAvx2, simd::PhiloxBlocksAvx512,
                   counter_[0], counter_[1], counter_[2], counter_[3], key_[0], key_[1], out + k,
                   blocks);
    counter_[0] += blocks;
    k += 4 * blocks;
  }
  std::uint64_t c0 = counter_[0], c1 = counter_[1];
  const std::uint64_t c2 = counter_[2], c3 = counter_[3], k0 = key_[0], k1 = key_[1];
  for (; k + 4 <= n; k += 4) {
    philox::Block(c0, c1, c2, c3, k0, k1, out + k);
    if (++c0 == 0) ++c1;
  }
  counter_[0] = c0;
  counter_[1] = c1;
  while (k < n) out[k++] = NextU64();
}

double Rng::UniformOpenZero() {
  return (static_cast<double>(NextU64() >> 11) + 1.0) * kTwoPow53Inv;
}

double Rng::Normal() {
  if (have_spare_normal_) {
    have_spare_normal_ = false;
    return spare_normal_;
  }
  const double r = std::sqrt(-2.0 * std::log(UniformOpenZero()));
  const double phi = 2.0 * std::numbers::pi * Uniform();
  spare_normal_ = r * std::sin(phi);
  have_spare_normal_ = true;
  return r * std::cos(phi);
}

std::uint64_t Rng::Below(std::uint64_t n) {
  // Lemire, "Fast random integer generation in an interval" (2019), Algorithm 5.
  U128 m = static_cast<U128>(NextU64()) * n;
  auto low = static_cast<std::uint64_t>(m);
  if (low < n) {
    const std::uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      m = static_cast<U128>(NextU64()) * n;
      low = static_cast<std::uint64_t>(m);
    }
  }
  return static_cast<std::uint64_t>(m >> 64);
}

void Rng::FillNormal(double* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = Normal();
}

void Rng::FillUniform(double* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = Uniform();
}

}  // namespace mcb
