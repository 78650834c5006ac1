#pragma once
// Function multiversioning by hand for the particle filter's hot kernels. A kernel's body is an
// always-inline function over raw columns, compiled twice: in a plain function for baseline
// x86-64 (SSE2, what the build targets) and in a function marked MCB_TARGET_AVX2, where GCC
// vectorises the same loop 4-wide (one exception: the ziggurat's AVX2 rectangle test is written
// with intrinsics doing the same operations, see ziggurat.cpp, because GCC 12 does not vectorise
// its table lookups). The kernel's public entry point calls one of the two through
// Dispatch(): the AVX2 variant when the CPU has AVX2, unless MCBENCH_SIMD=baseline is set in the
// environment (read once per process; for checking and for measuring the baseline path).
//
// Contract (DESIGN.md, Determinism): both variants give bit-identical results. The bodies use
// only IEEE add, sub, mul, div, sqrt, compares, selects and integer operations, which round the
// same at every vector width; no FMA (target "avx2" does not enable it, and the engine builds
// with -ffp-contract=off), no reassociation (no -ffast-math: GCC never vectorises an FP
// reduction, and the kernels that sum keep explicit lane accumulators combined in a fixed order)
// and no libm inside a vectorised loop. Each pair is run both ways on the same inputs by
// tests/engine/robots/planar/simd_kernels_test.cpp. Eigen expressions are not used in the bodies:
// Eigen picks its packet width at compile time from macros, not from the target attribute.
#include <utility>

#if defined(__x86_64__) && defined(__GNUC__)
#define MCB_HAVE_AVX2_VARIANTS 1
#define MCB_TARGET_AVX2 __attribute__((target("avx2")))
#else
#define MCB_HAVE_AVX2_VARIANTS 0
#define MCB_TARGET_AVX2
#endif
// Forces a kernel body into each variant, so it is compiled with that variant's instruction set.
#define MCB_KERNEL_INLINE [[gnu::always_inline]] inline

namespace mcb::simd {

enum class Level { kBaseline, kAvx2 };

// The variant every dispatched kernel runs in this process (decided on first use).
Level ActiveLevel();
const char* LevelName(Level level);

template <class Fn, class... Args>
decltype(auto) Dispatch(Fn* baseline, Fn* avx2, Args&&... args) {
  return (ActiveLevel() == Level::kAvx2 ? avx2 : baseline)(std::forward<Args>(args)...);
}

}  // namespace mcb::simd
