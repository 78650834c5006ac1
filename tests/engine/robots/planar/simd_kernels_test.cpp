// The multiversioned kernels (engine/src/robots/planar/simd_kernels.h): the baseline (SSE2), AVX2
// and AVX-512 variants give the same bits on the same inputs, including large angles, non-finite
// values and column lengths that are not a multiple of the vector width (of 4 or 8); the fused
// passes give what the separate ones gave; and the shared scalar cores agree with libm to a few
// ulp. A variant the CPU cannot run is left out of the comparison (the development machine has
// all three).
#include "robots/planar/simd_kernels.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <numbers>
#include <vector>

#include "robots/planar/fast_math_inline.h"
#include "mcb/core/angle.h"
#include "mcb/core/random.h"
#include "mcb/robots/planar/resample.h"

namespace mcb {
namespace {


bool HaveAvx2() {
#if MCB_HAVE_AVX2_VARIANTS
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

bool HaveAvx512() {
#if MCB_HAVE_AVX2_VARIANTS
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw");
#else
  return false;
#endif
}

#define MCB_REQUIRE_AVX2() \
  if (!HaveAvx2()) GTEST_SKIP() << "this CPU has no AVX2"

// A kernel's variants that this CPU runs, the baseline first.
template <class Fn>
struct Variant {
  const char* name;
  Fn* fn;
};
template <class Fn>
std::vector<Variant<Fn>> Variants(Fn* baseline, Fn* avx2, Fn* avx512) {
  std::vector<Variant<Fn>> v{{"baseline", baseline}};
  if (HaveAvx2()) v.push_back({"avx2", avx2});
  if (HaveAvx512()) v.push_back({"avx512", avx512});
  return v;
}

TEST(SimdKernels, TheWidestVariantTheCpuHasIsActive) {
  const char* forced = std::getenv("MCBENCH_SIMD");
  if (forced != nullptr) GTEST_SKIP() << "MCBENCH_SIMD is set";
  const simd::Level expected = HaveAvx512() ? simd::Level::kAvx512
                               : HaveAvx2() ? simd::Level::kAvx2
                                            : simd::Level::kBaseline;
  EXPECT_EQ(simd::ActiveLevel(), expected) << simd::LevelName(simd::ActiveLevel());
}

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
  std::vector<double> s0(a.size()), c0(a.size());
  simd::SinCosBaseline(a.data(), s0.data(), c0.data(), a.size());
  for (const auto& v : Variants(simd::SinCosBaseline, simd::SinCosAvx2, simd::SinCosAvx512)) {
    SCOPED_TRACE(v.name);
    std::vector<double> s1(a.size()), c1(a.size());
    v.fn(a.data(), s1.data(), c1.data(), a.size());
    ExpectSameBits(s0, s1, "sin");
    ExpectSameBits(c0, c1, "cos");
  }
}

TEST(SimdKernels, ZigguratCandidateVariantsAgreeBitForBit) {
  MCB_REQUIRE_AVX2();
  for (std::size_t n : {1u, 3u, 4u, 7u, 8u, 9u, 15u, 512u, 1001u}) {
    Rng rng = MakeStream(6, n, Purpose::kFilter);
    std::vector<std::uint64_t> words((n + 1) / 2);
    rng.FillU64(words.data(), words.size());
    std::vector<double> v0(n);
    std::vector<std::uint32_t> r0(n);
    const std::size_t k0 = simd::ZigguratCandidatesBaseline(words.data(), n, v0.data(), r0.data());
    if (n == 1001) {
      EXPECT_GT(k0, 0u);  // the rejection path is exercised
    }
    for (const auto& v : Variants(simd::ZigguratCandidatesBaseline, simd::ZigguratCandidatesAvx2,
                                  simd::ZigguratCandidatesAvx512)) {
      SCOPED_TRACE(v.name);
      std::vector<double> v1(n);
      std::vector<std::uint32_t> r1(n);
      const std::size_t k1 = v.fn(words.data(), n, v1.data(), r1.data());
      ExpectSameBits(v0, v1, "candidate");
      ASSERT_EQ(k0, k1) << n;
      for (std::size_t r = 0; r < k0; ++r) EXPECT_EQ(r0[r], r1[r]);
    }
  }
}

struct MoveCase {
  std::vector<double> x, y, h, cos_h, sin_h;
};

using MoveFn = decltype(simd::MoveParticlesBaseline);
MoveCase RunMove(MoveFn* move, const simd::MoveTerms& m, std::size_t n, std::uint64_t seed) {
  Rng rng = MakeStream(seed, 0, Purpose::kFilter);
  MoveCase c{Uniform(rng, n, -5, 5), Uniform(rng, n, -5, 5), Uniform(rng, n, -std::numbers::pi, std::numbers::pi),
             std::vector<double>(n), std::vector<double>(n)};
  const std::vector<double> n1 = Normals(rng, n), n2 = Normals(rng, n), n3 = Normals(rng, n);
  move(m, n1.data(), n2.data(), n3.data(), c.x.data(), c.y.data(), c.h.data(), c.cos_h.data(),
       c.sin_h.data(), n);
  return c;
}

// Small final rotations take the angle-addition path; a large one anywhere (the second case)
// sends the whole column to the full sin/cos.
TEST(SimdKernels, MoveVariantsAgreeBitForBitAndGiveTheTrigOfTheNewHeading) {
  const simd::MoveTerms small{0.05, 0.01, 0.3, 0.02, -0.04, 0.01};
  const simd::MoveTerms large{0.05, 0.01, 0.3, 0.02, 2.5, 0.5};
  for (const simd::MoveTerms& m : {small, large}) {
    const MoveCase b = RunMove(simd::MoveParticlesBaseline, m, 1003, 8);
    for (std::size_t i = 0; i < b.h.size(); ++i) {
      ASSERT_GE(b.h[i], -std::numbers::pi);
      ASSERT_LT(b.h[i], std::numbers::pi);
      ASSERT_NEAR(b.cos_h[i], std::cos(b.h[i]), 2e-15);
      ASSERT_NEAR(b.sin_h[i], std::sin(b.h[i]), 2e-15);
    }
    for (const auto& v : Variants(simd::MoveParticlesBaseline, simd::MoveParticlesAvx2,
                                  simd::MoveParticlesAvx512)) {
      SCOPED_TRACE(v.name);
      const MoveCase a = RunMove(v.fn, m, 1003, 8);
      ExpectSameBits(b.x, a.x, "x");
      ExpectSameBits(b.y, a.y, "y");
      ExpectSameBits(b.h, a.h, "h");
      ExpectSameBits(b.cos_h, a.cos_h, "cos_h");
      ExpectSameBits(b.sin_h, a.sin_h, "sin_h");
    }
  }
}

std::vector<double> TestLogWeights(std::size_t n) {
  Rng rng = MakeStream(9, n, Purpose::kFilter);
  std::vector<double> lw = Uniform(rng, n, -800, 0);
  if (n > 10) {
    lw[3] = -INFINITY;
    lw[10] = NAN;
  }
  if (n > 500) lw[500] = 12.0;
  return lw;
}

TEST(SimdKernels, NormalizeWeightsVariantsAgreeBitForBit) {
  MCB_REQUIRE_AVX2();
  for (std::size_t n : {1u, 2u, 5u, 9u, 1001u}) {
    const std::vector<double> lw = TestLogWeights(n);
    std::vector<double> w0(n);
    double ln0 = 0;
    const double e0 = simd::NormalizeWeightsBaseline(lw.data(), w0.data(), n, &ln0);
    for (const auto& v : Variants(simd::NormalizeWeightsBaseline, simd::NormalizeWeightsAvx2,
                                  simd::NormalizeWeightsAvx512)) {
      SCOPED_TRACE(v.name);
      std::vector<double> w1(n);
      double ln1 = 0;
      const double e1 = v.fn(lw.data(), w1.data(), n, &ln1);
      ExpectSameBits(w0, w1, "w");
      EXPECT_EQ(std::bit_cast<std::uint64_t>(e0), std::bit_cast<std::uint64_t>(e1)) << n;
      EXPECT_EQ(std::bit_cast<std::uint64_t>(ln0), std::bit_cast<std::uint64_t>(ln1)) << n;
    }
  }
}

// The bisection's ESS (TemperedEss, every variant and the public entry) against what it replaced:
// NormalizeWeights of the stored base + phi loglik (an Eigen expression), bit for bit, including
// -inf and NaN entries, tails of 1-3, phi 0 and a case with no finite log-weight.
TEST(SimdKernels, TemperedEssIsTheNormalisationsEssBitForBit) {
  for (std::size_t n : {1u, 2u, 5u, 9u, 1001u}) {
    const std::vector<double> b = TestLogWeights(n);
    Rng rng = MakeStream(19, n, Purpose::kFilter);
    std::vector<double> l = Uniform(rng, n, -60, 0);
    if (n > 7) l[7] = -INFINITY;
    const Eigen::ArrayXd base = Eigen::Map<const Eigen::ArrayXd>(b.data(), static_cast<Eigen::Index>(n));
    const Eigen::ArrayXd loglik = Eigen::Map<const Eigen::ArrayXd>(l.data(), static_cast<Eigen::Index>(n));
    for (double phi : {0.0, 0.3, 1.0}) {
      SCOPED_TRACE(testing::Message() << "n " << n << " phi " << phi);
      const Eigen::ArrayXd lw = base + phi * loglik;
      Eigen::ArrayXd w_ref;
      const double ess_ref = NormalizeWeights(lw, &w_ref);
      std::vector<double> e(n);
      for (const auto& v : Variants(simd::TemperedEssBaseline, simd::TemperedEssAvx2,
                                    simd::TemperedEssAvx512)) {
        SCOPED_TRACE(v.name);
        EXPECT_EQ(std::bit_cast<std::uint64_t>(v.fn(b.data(), l.data(), phi, e.data(), n)),
                  std::bit_cast<std::uint64_t>(ess_ref));
      }
      Eigen::ArrayXd s_lw, s_w;
      EXPECT_EQ(std::bit_cast<std::uint64_t>(TemperedEss(base, loglik, phi, &s_lw, &s_w)),
                std::bit_cast<std::uint64_t>(ess_ref));
    }
  }
  const Eigen::ArrayXd none = Eigen::ArrayXd::Constant(6, -INFINITY), zero = Eigen::ArrayXd::Zero(6);
  Eigen::ArrayXd s_lw, s_w;
  EXPECT_EQ(TemperedEss(none, zero, 0.5, &s_lw, &s_w), 6.0);  // uniform weights, as NormalizeWeights
}

// Augmented recovery's likelihood sum: every variant the same bits, within a few ulp of libm's
// exp summed in order (the tails of 1-3 add only their own entries, -inf adds 0), and false for
// a positive or NaN scaled entry, where the filter falls back to libm.
TEST(SimdKernels, SumExpScaledVariantsAgreeBitForBitAndWithLibm) {
  for (std::size_t n : {1u, 2u, 5u, 9u, 1001u}) {
    SCOPED_TRACE(testing::Message() << "n " << n);
    Rng rng = MakeStream(23, n, Purpose::kFilter);
    std::vector<double> l = Uniform(rng, n, -60, 0);
    if (n > 7) l[7] = -INFINITY;
    const double scale = 1.0 / 3.0;
    double ref = 0.0;
    for (double v : l) ref += std::exp(v * scale);
    double sum0 = -1.0;
    ASSERT_TRUE(simd::SumExpScaledBaseline(l.data(), scale, n, &sum0));
    EXPECT_NEAR(sum0, ref, 1e-14 * ref);
    for (const auto& v : Variants(simd::SumExpScaledBaseline, simd::SumExpScaledAvx2,
                                  simd::SumExpScaledAvx512)) {
      SCOPED_TRACE(v.name);
      double sum = -1.0;
      ASSERT_TRUE(v.fn(l.data(), scale, n, &sum));
      EXPECT_EQ(std::bit_cast<std::uint64_t>(sum), std::bit_cast<std::uint64_t>(sum0));
      for (double bad : {1e-3, static_cast<double>(NAN)}) {
        std::vector<double> o = l;
        o[n - 1] = bad;
        double untouched = -1.0;
        EXPECT_FALSE(v.fn(o.data(), scale, n, &untouched)) << bad;
        EXPECT_EQ(untouched, -1.0);
      }
    }
  }
}

// The bisection's screen (TemperedEssAtLeast): the approximate ESS of every variant (the same
// bits) within 1e-7 of TemperedEss's, on spread-out log-weights (-inf and NaN among them) and on
// close ones; and the screened comparison equal to TemperedEss's for targets far from, near to
// and at the ESS (within the margin the exact ESS decides, beyond it the approximation).
TEST(SimdKernels, TemperedEssScreenDecidesAsTemperedEss) {
  for (std::size_t n : {1u, 2u, 5u, 9u, 1001u, 4099u}) {
    for (int spread : {0, 1}) {
      Rng rng = MakeStream(29, 10 * n + spread, Purpose::kFilter);
      const std::vector<double> b = spread ? TestLogWeights(n) : Uniform(rng, n, -4, 0);
      std::vector<double> l = Uniform(rng, n, -60, 0);
      if (n > 7) l[7] = -INFINITY;
      const Eigen::ArrayXd base =
          Eigen::Map<const Eigen::ArrayXd>(b.data(), static_cast<Eigen::Index>(n));
      const Eigen::ArrayXd loglik =
          Eigen::Map<const Eigen::ArrayXd>(l.data(), static_cast<Eigen::Index>(n));
      for (double phi : {0.0, 0.004, 0.03, 0.3, 1.0}) {
        SCOPED_TRACE(testing::Message() << "n " << n << " spread " << spread << " phi " << phi);
        Eigen::ArrayXd s_lw, s_w;
        const double exact = TemperedEss(base, loglik, phi, &s_lw, &s_w);
        const double approx0 = simd::TemperedEssApproxBaseline(b.data(), l.data(), phi, n);
        EXPECT_NEAR(approx0, exact, 1e-7 * exact);
        for (const auto& v : Variants(simd::TemperedEssApproxBaseline,
                                      simd::TemperedEssApproxAvx2,
                                      simd::TemperedEssApproxAvx512)) {
          SCOPED_TRACE(v.name);
          EXPECT_EQ(std::bit_cast<std::uint64_t>(v.fn(b.data(), l.data(), phi, n)),
                    std::bit_cast<std::uint64_t>(approx0));
        }
        for (double target : {0.5 * exact, exact * (1 - 2e-6), exact * (1 - 5e-7),
                              std::nextafter(exact, 0.0), exact, std::nextafter(exact, 1e300),
                              exact * (1 + 5e-7), exact * (1 + 2e-6), 2.0 * exact}) {
          EXPECT_EQ(TemperedEssAtLeast(base, loglik, phi, target, &s_lw, &s_w), exact >= target)
              << "target " << target << " ess " << exact;
        }
      }
    }
  }
  // No finite log-weight: NaN from the kernel, and the uniform weights' ESS decides.
  const Eigen::ArrayXd none = Eigen::ArrayXd::Constant(6, -INFINITY), zero = Eigen::ArrayXd::Zero(6);
  EXPECT_TRUE(std::isnan(simd::TemperedEssApproxBaseline(none.data(), zero.data(), 0.5, 6)));
  Eigen::ArrayXd s_lw, s_w;
  EXPECT_TRUE(TemperedEssAtLeast(none, zero, 0.5, 6.0, &s_lw, &s_w));
  EXPECT_FALSE(TemperedEssAtLeast(none, zero, 0.5, std::nextafter(6.0, 7.0), &s_lw, &s_w));
}

struct PoseColumns {
  std::vector<double> w, x, y, h, c, s;
};
PoseColumns TestPoses(std::size_t n, std::uint64_t seed) {
  Rng rng = MakeStream(10, seed * 10000 + n, Purpose::kFilter);
  PoseColumns p{Uniform(rng, n, 0, 1), Uniform(rng, n, -3, 3), Uniform(rng, n, -3, 3),
                Uniform(rng, n, 2.9, 3.5), std::vector<double>(n), std::vector<double>(n)};
  for (double& a : p.h) a = WrapAngle(a);  // straddles the seam
  simd::SinCosBaseline(p.h.data(), p.s.data(), p.c.data(), n);
  return p;
}

TEST(SimdKernels, PoseMomentsVariantsAgreeBitForBit) {
  MCB_REQUIRE_AVX2();
  for (std::size_t n : {1u, 6u, 9u, 1001u}) {
    const PoseColumns p = TestPoses(n, 1);
    std::vector<double> m0(9);
    simd::PoseMomentsBaseline(p.w.data(), p.x.data(), p.y.data(), p.h.data(), p.c.data(),
                              p.s.data(), n, nullptr, m0.data());
    for (const auto& v : Variants(simd::PoseMomentsBaseline, simd::PoseMomentsAvx2,
                                  simd::PoseMomentsAvx512)) {
      SCOPED_TRACE(v.name);
      std::vector<double> m1(9);
      v.fn(p.w.data(), p.x.data(), p.y.data(), p.h.data(), p.c.data(), p.s.data(), n, nullptr,
           m1.data());
      ExpectSameBits(m0, m1, "moments");
    }
  }
}

// The fused normalisation of the filter (three passes) gives what NormalizeWeights, then
// RenormalizeLogWeights, then the estimate's own first pass gave, bit for bit, in every variant.
TEST(SimdKernels, FusedFilterNormalisationEqualsTheSeparatePasses) {
  for (std::size_t n : {1u, 2u, 5u, 9u, 1001u}) {
    const std::vector<double> lw = TestLogWeights(n);
    const PoseColumns p = TestPoses(n, 2);
    // The separate passes (the public functions, as the filter called them before).
    Eigen::ArrayXd lw_ref = Eigen::Map<const Eigen::ArrayXd>(lw.data(), Eigen::Index(n));
    Eigen::ArrayXd w_ref;
    double ln_ref = 0;
    const double ess_ref = NormalizeWeights(lw_ref, &w_ref, &ln_ref);
    RenormalizeLogWeights(ln_ref, &lw_ref);
    std::vector<double> m_ref(9);
    simd::PoseMomentsBaseline(w_ref.data(), p.x.data(), p.y.data(), p.h.data(), p.c.data(),
                              p.s.data(), n, nullptr, m_ref.data());
    for (const auto& v :
         Variants(simd::NormalizeFilterWeightsBaseline, simd::NormalizeFilterWeightsAvx2,
                  simd::NormalizeFilterWeightsAvx512)) {
      SCOPED_TRACE(v.name);
      std::vector<double> l1 = lw, w1(n);
      double ln1 = 0, sums[4];
      const double ess = v.fn(l1.data(), w1.data(), p.x.data(), p.y.data(), p.c.data(),
                              p.s.data(), n, &ln1, sums);
      EXPECT_EQ(std::bit_cast<std::uint64_t>(ess), std::bit_cast<std::uint64_t>(ess_ref)) << n;
      EXPECT_EQ(std::bit_cast<std::uint64_t>(ln1), std::bit_cast<std::uint64_t>(ln_ref)) << n;
      ExpectSameBits(std::vector<double>(w_ref.begin(), w_ref.end()), w1, "w");
      ExpectSameBits(std::vector<double>(lw_ref.begin(), lw_ref.end()), l1, "renormalised lw");
      std::vector<double> m1(9);
      simd::PoseMomentsBaseline(w1.data(), p.x.data(), p.y.data(), p.h.data(), p.c.data(),
                                p.s.data(), n, sums, m1.data());
      ExpectSameBits(m_ref, m1, "moments from the fused sums");
    }
  }
  // No finite log-weight: uniform weights, every log-weight at the floor, no sums.
  std::vector<double> lw(7, -INFINITY), w(7);
  lw[2] = NAN;
  const PoseColumns p = TestPoses(7, 3);
  double ln = 0, sums[4];
  EXPECT_EQ(simd::NormalizeFilterWeightsBaseline(lw.data(), w.data(), p.x.data(), p.y.data(),
                                                 p.c.data(), p.s.data(), 7, &ln, sums),
            7.0);
  EXPECT_TRUE(std::isnan(ln));
  EXPECT_TRUE(std::isnan(sums[0]));
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(w[i], 1.0 / 7.0);
    EXPECT_NEAR(lw[i], std::log(1e-300), 1e-12);
  }
}

simd::SightingTerms TestSighting() {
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
  return z;
}

// n particles at random poses with random log-weights, and their headings' cos and sin: what a
// sighting pass reads.
struct SightingParticles {
  std::vector<double> x, y, lw, c, s;
};
SightingParticles RandomSightingParticles(std::size_t n, std::uint64_t seed) {
  Rng rng = MakeStream(seed, 0, Purpose::kFilter);
  SightingParticles p;
  p.x = Uniform(rng, n, -4, 4);
  p.y = Uniform(rng, n, -4, 4);
  const std::vector<double> h = Uniform(rng, n, -std::numbers::pi, std::numbers::pi);
  p.lw = Uniform(rng, n, -3, 0);
  p.c.resize(n);
  p.s.resize(n);
  simd::SinCosBaseline(h.data(), p.s.data(), p.c.data(), n);
  return p;
}

TEST(SimdKernels, SightingLogLikVariantsAgreeBitForBit) {
  MCB_REQUIRE_AVX2();
  const std::size_t n = 1003;
  const SightingParticles p = RandomSightingParticles(n, 11);
  const auto& [x, y, lw, c, s] = p;
  const simd::SightingTerms z = TestSighting();
  for (const bool first : {false, true}) {
    for (const bool last : {false, true}) {
      std::vector<double> l0(n, 0.5), w0 = lw;
      const bool a0 = simd::AddSightingLogLikBaseline(z, x.data(), y.data(), c.data(), s.data(),
                                                      l0.data(), last ? w0.data() : nullptr,
                                                      first, n);
      EXPECT_TRUE(a0);
      for (const auto& v : Variants(simd::AddSightingLogLikBaseline, simd::AddSightingLogLikAvx2,
                                    simd::AddSightingLogLikAvx512)) {
        SCOPED_TRACE(v.name);
        std::vector<double> l1(n, 0.5), w1 = lw;
        const bool a1 = v.fn(z, x.data(), y.data(), c.data(), s.data(), l1.data(),
                             last ? w1.data() : nullptr, first, n);
        ExpectSameBits(l0, l1, "loglik");
        ExpectSameBits(w0, w1, "log-weight");
        EXPECT_EQ(a0, a1);
      }
    }
  }
}

// The first sighting's pass writes 0 + ll (its old contents unread), the last one also adds the
// step's sum to the log-weights: the same bits as zeroing, adding every sighting, then adding
// the sum to the log-weights (what WeighSightings did in separate passes).
TEST(SimdKernels, SightingPassesFuseTheZeroingAndTheLogWeightUpdate) {
  const std::size_t n = 1003;
  const SightingParticles p = RandomSightingParticles(n, 12);
  const auto& [x, y, lw, c, s] = p;
  simd::SightingTerms z2 = TestSighting();
  z2.beacon_x_m = -1.0;
  z2.range_m = 3.1;
  const simd::SightingTerms zs[3] = {TestSighting(), z2, TestSighting()};
  std::vector<double> step_ref(n, 0.0), lw_ref = lw;
  for (const simd::SightingTerms& z : zs)
    simd::AddSightingLogLikBaseline(z, x.data(), y.data(), c.data(), s.data(), step_ref.data(),
                                    nullptr, false, n);
  for (std::size_t i = 0; i < n; ++i) lw_ref[i] += step_ref[i];
  for (const auto& v : Variants(simd::AddSightingLogLikBaseline, simd::AddSightingLogLikAvx2,
                                simd::AddSightingLogLikAvx512)) {
    SCOPED_TRACE(v.name);
    std::vector<double> step(n, 123.0), w = lw;  // stale contents must not matter
    for (int k = 0; k < 3; ++k)
      v.fn(zs[k], x.data(), y.data(), c.data(), s.data(), step.data(), k == 2 ? w.data() : nullptr,
           k == 0, n);
    ExpectSameBits(step_ref, step, "step log-likelihood");
    ExpectSameBits(lw_ref, w, "log-weight");
  }
}

TEST(FastMath, FourLaneExpEqualsTheScalarOneBitForBit) {
  std::vector<double> xs;
  for (double x = -720.0; x <= 0.0; x += 0.0137) xs.push_back(x);
  for (double x : {0.0, -0.0, -707.0, std::nextafter(-707.0, 0.0), -double(INFINITY),
                   double(NAN)})
    xs.push_back(x);
  while (xs.size() % 4 != 0) xs.push_back(-1.0);
  for (std::size_t i = 0; i < xs.size(); i += 4) {
    const fast::V4d e = fast::ExpNonPositive4(fast::Load4(xs.data() + i));
    for (std::size_t l = 0; l < 4; ++l)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(e[l]),
                std::bit_cast<std::uint64_t>(fast::ExpNonPositive(xs[i + l])))
          << xs[i + l];
  }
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
