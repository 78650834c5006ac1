// The multiversioned kernels (engine/src/robots/planar/simd_kernels.h): the baseline (SSE2) and AVX2
// variants give the same bits on the same inputs, including large angles, non-finite values and
// column lengths that are not a multiple of the vector width; and the shared scalar cores agree
// with libm to a few ulp. AVX2 comparisons are skipped on a CPU without AVX2.
#include "robots/planar/simd_kernels.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "robots/planar/fast_math_inline.h"
#include "mcb/core/angle.h"
#include "mcb/core/random.h"

namespace mcb {
namespace {


bool HaveAvx2() {
#if MCB_HAVE_AVX2_VARIANTS
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

#define MCB_REQUIRE_AVX2() \
  if (!HaveAvx2()) GTEST_SKIP() << "this CPU has no AVX2"

// Bitwise equality, so that -0 vs +0 and NaN payloads count too.
void ExpectSameBits(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a[i]), std::bit_cast<std::uint64_t>(b[i]))
        << what << "[" << i << "]: " << a[i] << " vs " << b[i];
}

std::vector<double> Uniform(Rng& rng, std::size_t n, double lo, double hi) {
  std::vector<double> v(n);
  for (double& x : v) x = rng.Uniform(lo, hi);
  return v;
}

std::vector<double> Normals(Rng& rng, std::size_t n) {
  std::vector<double> v(n);
  rng.FillNormal(v.data(), n);
  return v;
}

// Angles over many turns, near multiples of pi/4, and the seam.
std::vector<double> TestAngles() {
  Rng rng = MakeStream(5, 0, Purpose::kFilter);
  std::vector<double> a = Uniform(rng, 4001, -1e5, 1e5);
  for (int k = -40; k <= 40; ++k) {
    a.push_back(k * std::numbers::pi / 4);
    a.push_back(std::nextafter(k * std::numbers::pi / 4, 1e9));
    a.push_back(std::nextafter(k * std::numbers::pi / 4, -1e9));
  }
  for (double x : {0.0, -0.0, std::numbers::pi, -std::numbers::pi, 1e-300, 1e6, -1e6}) a.push_back(x);
  return a;
}

TEST(SimdKernels, SinCosVariantsAgreeBitForBit) {
  MCB_REQUIRE_AVX2();
  const std::vector<double> a = TestAngles();
  std::vector<double> s0(a.size()), c0(a.size()), s1(a.size()), c1(a.size());
  simd::SinCosBaseline(a.data(), s0.data(), c0.data(), a.size());
  simd::SinCosAvx2(a.data(), s1.data(), c1.data(), a.size());
  ExpectSameBits(s0, s1, "sin");
  ExpectSameBits(c0, c1, "cos");
}

TEST(SimdKernels, ZigguratCandidateVariantsAgreeBitForBit) {
  MCB_REQUIRE_AVX2();
  for (std::size_t n : {1u, 3u, 4u, 7u, 512u, 1001u}) {
    Rng rng = MakeStream(6, n, Purpose::kFilter);
    std::vector<std::uint64_t> words((n + 1) / 2);
    rng.FillU64(words.data(), words.size());
    std::vector<double> v0(n), v1(n);
    std::vector<std::uint32_t> r0(n), r1(n);
    const std::size_t k0 = simd::ZigguratCandidatesBaseline(words.data(), n, v0.data(), r0.data());
    const std::size_t k1 = simd::ZigguratCandidatesAvx2(words.data(), n, v1.data(), r1.data());
    ExpectSameBits(v0, v1, "candidate");
    ASSERT_EQ(k0, k1) << n;
    for (std::size_t r = 0; r < k0; ++r) EXPECT_EQ(r0[r], r1[r]);
  }
}

struct MoveCase {
  std::vector<double> x, y, h, cos_h, sin_h;
};

MoveCase RunMove(bool avx2, const simd::MoveTerms& m, std::size_t n, std::uint64_t seed) {
  Rng rng = MakeStream(seed, 0, Purpose::kFilter);
  MoveCase c{Uniform(rng, n, -5, 5), Uniform(rng, n, -5, 5), Uniform(rng, n, -std::numbers::pi, std::numbers::pi),
             std::vector<double>(n), std::vector<double>(n)};
  const std::vector<double> n1 = Normals(rng, n), n2 = Normals(rng, n), n3 = Normals(rng, n);
  (avx2 ? simd::MoveParticlesAvx2 : simd::MoveParticlesBaseline)(m, n1.data(), n2.data(), n3.data(),
                                                                 c.x.data(), c.y.data(), c.h.data(),
                                                                 c.cos_h.data(), c.sin_h.data(), n);
  return c;
}

// Small final rotations take the angle-addition path; a large one anywhere (the second case)
// sends the whole column to the full sin/cos.
TEST(SimdKernels, MoveVariantsAgreeBitForBitAndGiveTheTrigOfTheNewHeading) {
  const simd::MoveTerms small{0.05, 0.01, 0.3, 0.02, -0.04, 0.01};
  const simd::MoveTerms large{0.05, 0.01, 0.3, 0.02, 2.5, 0.5};
  for (const simd::MoveTerms& m : {small, large}) {
    const MoveCase b = RunMove(false, m, 1003, 8);
    for (std::size_t i = 0; i < b.h.size(); ++i) {
      ASSERT_GE(b.h[i], -std::numbers::pi);
      ASSERT_LT(b.h[i], std::numbers::pi);
      ASSERT_NEAR(b.cos_h[i], std::cos(b.h[i]), 2e-15);
      ASSERT_NEAR(b.sin_h[i], std::sin(b.h[i]), 2e-15);
    }
    if (!HaveAvx2()) continue;
    const MoveCase a = RunMove(true, m, 1003, 8);
    ExpectSameBits(b.x, a.x, "x");
    ExpectSameBits(b.y, a.y, "y");
    ExpectSameBits(b.h, a.h, "h");
    ExpectSameBits(b.cos_h, a.cos_h, "cos_h");
    ExpectSameBits(b.sin_h, a.sin_h, "sin_h");
  }
}

TEST(SimdKernels, NormalizeWeightsVariantsAgreeBitForBit) {
  MCB_REQUIRE_AVX2();
  Rng rng = MakeStream(9, 0, Purpose::kFilter);
  std::vector<double> lw = Uniform(rng, 1001, -800, 0);
  lw[3] = -INFINITY;
  lw[10] = NAN;
  lw[500] = 12.0;
  for (std::size_t n : {1u, 2u, 5u, 1001u}) {
    std::vector<double> w0(n), w1(n);
    double ln0 = 0, ln1 = 0;
    const double e0 = simd::NormalizeWeightsBaseline(lw.data(), w0.data(), n, &ln0);
    const double e1 = simd::NormalizeWeightsAvx2(lw.data(), w1.data(), n, &ln1);
    ExpectSameBits(w0, w1, "w");
    EXPECT_EQ(std::bit_cast<std::uint64_t>(e0), std::bit_cast<std::uint64_t>(e1)) << n;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(ln0), std::bit_cast<std::uint64_t>(ln1)) << n;
  }
}

TEST(SimdKernels, PoseMomentsVariantsAgreeBitForBit) {
  MCB_REQUIRE_AVX2();
  for (std::size_t n : {1u, 6u, 1001u}) {
    Rng rng = MakeStream(10, n, Purpose::kFilter);
    std::vector<double> w = Uniform(rng, n, 0, 1), x = Uniform(rng, n, -3, 3),
                        y = Uniform(rng, n, -3, 3), h = Uniform(rng, n, 2.9, 3.5);
    std::vector<double> c(n), s(n);
    for (double& a : h) a = WrapAngle(a);  // straddles the seam
    simd::SinCosBaseline(h.data(), s.data(), c.data(), n);
    std::vector<double> m0(9), m1(9);
    simd::PoseMomentsBaseline(w.data(), x.data(), y.data(), h.data(), c.data(), s.data(), n,
                              m0.data());
    simd::PoseMomentsAvx2(w.data(), x.data(), y.data(), h.data(), c.data(), s.data(), n, m1.data());
    ExpectSameBits(m0, m1, "moments");
  }
}

TEST(SimdKernels, SightingLogLikVariantsAgreeBitForBit) {
  MCB_REQUIRE_AVX2();
  const std::size_t n = 1003;
  Rng rng = MakeStream(11, 0, Purpose::kFilter);
  const std::vector<double> x = Uniform(rng, n, -4, 4), y = Uniform(rng, n, -4, 4),
                            h = Uniform(rng, n, -std::numbers::pi, std::numbers::pi);
  std::vector<double> c(n), s(n);
  simd::SinCosBaseline(h.data(), s.data(), c.data(), n);
  simd::SightingTerms z;
  z.cam_x_m = 0.1;
  z.cam_y_m = -0.02;
  z.cam_cos = std::cos(0.03);
  z.cam_sin = std::sin(0.03);
  z.beacon_x_m = 1.5;
  z.beacon_y_m = 0.5;
  z.range_m = 2.0;
  z.ux = std::cos(0.2);
  z.uy = std::sin(0.2);
  z.cos_d = std::cos(0.1);
  z.sin_d = std::sin(0.1);
  z.inv_var_r = 1.0 / (0.07 * 0.07 * 4);
  z.kappa_b = 1.0 / (0.05 * 0.05 * 4);
  z.kappa_t = 1.0 / (0.3 * 0.3 * 4);
  z.floor = -12.5;
  std::vector<double> l0(n, 0.5), l1(n, 0.5);
  const bool a0 =
      simd::AddSightingLogLikBaseline(z, x.data(), y.data(), c.data(), s.data(), l0.data(), n);
  const bool a1 =
      simd::AddSightingLogLikAvx2(z, x.data(), y.data(), c.data(), s.data(), l1.data(), n);
  ExpectSameBits(l0, l1, "loglik");
  EXPECT_EQ(a0, a1);
  EXPECT_TRUE(a0);
}

TEST(FastMath, ExpOfNonPositiveArgumentsIsWithinAnUlpOfLibm) {
  for (double x = -706.9; x <= 0.0; x += 0.0137) {
    const double e = fast::ExpNonPositive(x), ref = std::exp(x);
    ASSERT_LE(std::abs(e - ref), 1.0 * std::abs(std::nextafter(ref, 0.0) - ref)) << x;
  }
  EXPECT_EQ(fast::ExpNonPositive(0.0), 1.0);
  EXPECT_EQ(fast::ExpNonPositive(-708.0), 0.0);
  EXPECT_EQ(fast::ExpNonPositive(-INFINITY), 0.0);
  EXPECT_EQ(fast::ExpNonPositive(NAN), 0.0);
}

TEST(FastMath, WrapToPiMatchesWrapAngle) {
  for (double a : TestAngles()) {
    if (std::abs(a) > 1e5) continue;
    const double w = fast::WrapToPi(a);
    ASSERT_GE(w, -std::numbers::pi) << a;
    ASSERT_LT(w, std::numbers::pi) << a;
    ASSERT_NEAR(AngleDiff(w, WrapAngle(a)), 0.0, 1e-10) << a;
  }
}

}  // namespace
}  // namespace mcb
