// Sin/cos: Cephes (Moshier 1989) sin.c polynomials with a three-part Cody-Waite reduction.
// Normals: Doornik, "An improved ziggurat method to generate normal random samples" (2005),
// ZIGNOR, built on Marsaglia & Tsang, "The ziggurat method for generating random variables",
// J. Stat. Software 5(8), 2000.
#include "mcb/filters/fast_math.h"

#include <array>
#include <cmath>
#include <cstdint>

namespace mcb {

void SinCos(const double* a, double* s, double* c, std::size_t n) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kRoundMagic = 6755399441055744.0;  // 1.5 * 2^52
  // pi/2 split in three parts (Cephes DP1..DP3 scaled by 2).
  constexpr double kP1 = 1.5707962512969971, kP2 = 7.5497894158615964e-08,
                   kP3 = 5.3903029534742384e-15;
  constexpr double s1 = 1.58962301576546568060e-10, s2 = -2.50507477628578072866e-8,
                   s3 = 2.75573136213857245213e-6, s4 = -1.98412698295895385996e-4,
                   s5 = 8.33333333332211858878e-3, s6 = -1.66666666666666307295e-1;
  constexpr double c1 = -1.13585365213876817300e-11, c2 = 2.08757008419747316778e-9,
                   c3 = -2.75573141792967388112e-7, c4 = 2.48015872888517045348e-5,
                   c5 = -1.38888888888730564116e-3, c6 = 4.16666666666665929218e-2;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = a[i];
    // Round to nearest by the 1.5 * 2^52 trick (exact for |x| < 2^50), then the quadrant
    // k = q mod 4 in {-2, -1, 0, 1, 2}, all in doubles so that the selects vectorise.
    const double q = (x * kTwoOverPi + kRoundMagic) - kRoundMagic;
    const double k = q - 4.0 * ((q * 0.25 + kRoundMagic) - kRoundMagic);
    const double r = ((x - q * kP1) - q * kP2) - q * kP3;
    const double z = r * r;
    const double sr = r + r * z * (((((s1 * z + s2) * z + s3) * z + s4) * z + s5) * z + s6);
    const double cr = 1.0 - 0.5 * z + z * z * (((((c1 * z + c2) * z + c3) * z + c4) * z + c5) * z + c6);
    // cos(k pi/2) and sin(k pi/2) in {0, +-1} as exact integer polynomials of k (no branches,
    // so the loop vectorises); the rotation by them is then exact.
    const double k2 = k * k;
    const double cq = (6.0 - 7.0 * k2 + k2 * k2) / 6.0;
    const double sq = k * (4.0 - k2) / 3.0;
    s[i] = sr * cq + cr * sq;
    c[i] = cr * cq - sr * sq;
  }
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
