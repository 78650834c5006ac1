// Philox4x64-10: constants and round function from Random123 (Salmon et al., SC'11, Table 2).
#include "mcb/core/random.h"

#include <cmath>
#include <numbers>

namespace mcb {
namespace {

__extension__ typedef unsigned __int128 U128;  // GCC/Clang 128-bit product

constexpr std::uint64_t kM0 = 0xD2E7470EE14C6C93ULL;
constexpr std::uint64_t kM1 = 0xCA5A826395121157ULL;
constexpr std::uint64_t kW0 = 0x9E3779B97F4A7C15ULL;  // golden ratio
constexpr std::uint64_t kW1 = 0xBB67AE8584CAA73BULL;  // sqrt(3) - 1

inline void MulHiLo(std::uint64_t a, std::uint64_t b, std::uint64_t* hi, std::uint64_t* lo) {
  const U128 p = static_cast<U128>(a) * b;
  *hi = static_cast<std::uint64_t>(p >> 64);
  *lo = static_cast<std::uint64_t>(p);
}

constexpr double kTwoPow53Inv = 1.0 / 9007199254740992.0;

}  // namespace

std::array<std::uint64_t, 4> Philox4x64(std::array<std::uint64_t, 4> c,
                                        std::array<std::uint64_t, 2> k) {
  for (int round = 0; round < 10; ++round) {
    std::uint64_t hi0, lo0, hi1, lo1;
    MulHiLo(kM0, c[0], &hi0, &lo0);
    MulHiLo(kM1, c[2], &hi1, &lo1);
    c = {hi1 ^ c[1] ^ k[0], lo1, hi0 ^ c[3] ^ k[1], lo0};
    k[0] += kW0;
    k[1] += kW1;
  }
  return c;
}

Rng::Rng(const StreamKey& key)
    : key_{key.seed, key.trial},
      counter_{0, 0, key.purpose, key.substream} {}

void Rng::Refill() {
  block_ = Philox4x64(counter_, key_);
  if (++counter_[0] == 0) ++counter_[1];
  next_ = 0;
}

void Rng::FillU64(std::uint64_t* out, std::size_t n) {
  std::size_t k = 0;
  while (k < n && next_ < 4) out[k++] = block_[static_cast<std::size_t>(next_++)];
  // Whole blocks: the counter sequence of Refill(), written in place.
  for (; k + 4 <= n; k += 4) {
    const std::array<std::uint64_t, 4> b = Philox4x64(counter_, key_);
    if (++counter_[0] == 0) ++counter_[1];
    out[k] = b[0];
    out[k + 1] = b[1];
    out[k + 2] = b[2];
    out[k + 3] = b[3];
  }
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
