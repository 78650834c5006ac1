#pragma once
// Function multiversioning by hand for the particle filter's hot kernels. A kernel's body is an
// always-inline function over raw columns, compiled three times: in a plain function for
// baseline x86-64 (SSE2, what the build targets), in a function marked MCB_TARGET_AVX2, where GCC
// vectorises the same loop 4-wide, and in one marked MCB_TARGET_AVX512, 8-wide (one exception:
// the ziggurat's rectangle test is written with intrinsics doing the same operations, see
// core/ziggurat.cpp, because GCC 12 does not vectorise its table lookups). The kernel's public entry
// point calls one of the three through Dispatch(): the widest the CPU has, unless MCBENCH_SIMD
// is set in the environment to "baseline" or "avx2" (at most that variant; read once per
// process; for checking and for measuring the narrower paths).
//
// Contract (DESIGN.md, Determinism): every variant gives bit-identical results. The bodies use
// only IEEE add, sub, mul, div, sqrt, compares, selects and integer operations, which round the
// same at every vector width; no FMA (the engine builds with -ffp-contract=off, so GCC never
// contracts a * b + c, although the AVX-512 target implies FMA), no reassociation (no -ffast-math:
// GCC never vectorises an FP reduction, and the kernels that sum keep explicit lane accumulators
// combined in a fixed order) and no libm inside a vectorised loop. Each kernel's variants are run
// on the same inputs by tests/engine/robots/planar/simd_kernels_test.cpp (Philox's by
// tests/engine/core/philox_blocks_test.cpp). Eigen expressions are not used in the bodies: Eigen
// picks its packet width at compile time from macros, not from the target attribute.
#include <utility>

#if defined(__x86_64__) && defined(__GNUC__)
#define MCB_HAVE_AVX2_VARIANTS 1
#define MCB_TARGET_AVX2 __attribute__((target("avx2")))
// AVX-512 Foundation with the DQ (64-bit integer <-> double), VL (its instructions on ymm/xmm)
// and BW extensions: what every AVX-512 CPU since Skylake-SP has.
#define MCB_TARGET_AVX512 __attribute__((target("avx512f,avx512dq,avx512vl,avx512bw")))
#else
#define MCB_HAVE_AVX2_VARIANTS 0
#define MCB_TARGET_AVX2
#define MCB_TARGET_AVX512
#endif
// Forces a kernel body into each variant, so it is compiled with that variant's instruction set.
#define MCB_KERNEL_INLINE [[gnu::always_inline]] inline

namespace mcb::simd {

enum class Level { kBaseline, kAvx2, kAvx512 };

// The variant every dispatched kernel runs in this process (decided on first use).
Level ActiveLevel();
const char* LevelName(Level level);

template <class Fn, class... Args>
decltype(auto) Dispatch(Fn* baseline, Fn* avx2, Fn* avx512, Args&&... args) {
  const Level level = ActiveLevel();
  Fn* fn = level == Level::kAvx512 ? avx512 : (level == Level::kAvx2 ? avx2 : baseline);
  return fn(std::forward<Args>(args)...);
}

}  // namespace mcb::simd
