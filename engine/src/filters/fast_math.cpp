// Column sin/cos for the particle filter: the scalar core (fast_math_inline.h: Cephes sin.c
// polynomials, Moshier 1989, three-part Cody-Waite reduction) over a column, in the baseline and
// AVX2 variants of simd_dispatch.h.
// Normals: Doornik, "An improved ziggurat method to generate normal random samples" (2005),
// ZIGNOR, built on Marsaglia & Tsang, "The ziggurat method for generating random variables",
// J. Stat. Software 5(8), 2000.
#include "mcb/filters/fast_math.h"

#include <array>
#include <cmath>
#include <cstdint>

#include "filters/fast_math_inline.h"
#include "filters/simd_kernels.h"

namespace mcb {
namespace {

MCB_KERNEL_INLINE void SinCosColumn(const double* a, double* s, double* c, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) fast::SinCosOne(a[i], s + i, c + i);
}

}  // namespace

namespace simd {
void SinCosBaseline(const double* a, double* s, double* c, std::size_t n) {
  SinCosColumn(a, s, c, n);
}
MCB_TARGET_AVX2 void SinCosAvx2(const double* a, double* s, double* c, std::size_t n) {
  SinCosColumn(a, s, c, n);
}
}  // namespace simd

void SinCos(const double* a, double* s, double* c, std::size_t n) {
  simd::Dispatch(simd::SinCosBaseline, simd::SinCosAvx2, a, s, c, n);
}

namespace {

constexpr int kBlocks = 128;
constexpr double kR = 3.442619855899;            // start of the tail
constexpr double kV = 9.91256303526217e-3;       // area of each block

struct ZigguratTables {
  std::array<double, kBlocks + 1> x;
  std::array<double, kBlocks> ratio;  // x[i + 1] / x[i]
  ZigguratTables() {
    double f = std::exp(-0.5 * kR * kR);
    x[0] = kV / f;
    x[1] = kR;
    x[kBlocks] = 0.0;
    for (int i = 2; i < kBlocks; ++i) {
      x[static_cast<std::size_t>(i)] = std::sqrt(-2.0 * std::log(kV / x[static_cast<std::size_t>(i - 1)] + f));
      f = std::exp(-0.5 * x[static_cast<std::size_t>(i)] * x[static_cast<std::size_t>(i)]);
    }
    for (int i = 0; i < kBlocks; ++i)
      ratio[static_cast<std::size_t>(i)] = x[static_cast<std::size_t>(i + 1)] / x[static_cast<std::size_t>(i)];
  }
};

const ZigguratTables& Tables() {
  static const ZigguratTables tables;  // constant after first use (thread-safe init)
  return tables;
}

double Tail(Rng& rng, bool negative) {
  double x, y;
  do {
    x = std::log(rng.UniformOpenZero()) / kR;
    y = std::log(rng.UniformOpenZero());
  } while (-2.0 * y < x * x);
  return negative ? x - kR : kR - x;
}

}  // namespace

void FillStandardNormal(Rng& rng, double* out, std::size_t n) {
  const ZigguratTables& t = Tables();
  // Each 64-bit word gives two 32-bit draws: low 7 bits the block, top 24 bits u in [-1, 1)
  // (resolution 2^-23, far below any noise scale the filter uses). A leftover half at the end is
  // dropped, so the output depends only on (stream state, n).
  std::uint64_t word = 0;
  bool have_half = false;
  auto next32 = [&]() -> std::uint32_t {
    if (have_half) {
      have_half = false;
      return static_cast<std::uint32_t>(word >> 32);
    }
    word = rng.NextU64();
    have_half = true;
    return static_cast<std::uint32_t>(word);
  };
  for (std::size_t k = 0; k < n; ++k) {
    for (;;) {
      const std::uint32_t bits = next32();
      const double u = static_cast<double>(bits >> 8) * (2.0 / 16777216.0) - 1.0;
      const auto i = static_cast<std::size_t>(bits & 0x7F);
      if (std::abs(u) < t.ratio[i]) {
        out[k] = u * t.x[i];
        break;
      }
      if (i == 0) {
        out[k] = Tail(rng, u < 0.0);
        break;
      }
      const double x = u * t.x[i];
      const double f0 = std::exp(-0.5 * (t.x[i] * t.x[i] - x * x));
      const double f1 = std::exp(-0.5 * (t.x[i + 1] * t.x[i + 1] - x * x));
      if (f1 + rng.Uniform() * (f0 - f1) < 1.0) {
        out[k] = x;
        break;
      }
    }
  }
}

}  // namespace mcb
