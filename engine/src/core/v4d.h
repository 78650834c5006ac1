#pragma once
// Four double lanes as a GCC vector: one ymm register under AVX2, two xmm under SSE2, the same
// element-wise IEEE operations either way, so a loop over them gives the same bits at any vector
// width. Its loads and stores are always inline, so each dispatched variant
// (core/simd_dispatch.h) compiles them with its own instruction set. Used by the particle
// filter's kernels (robots/planar/fast_math_inline.h) and the rail EKF's error states and bound
// (robots/rail/rail_error_states_n.h).
#include "core/simd_dispatch.h"

// V4d never crosses a real function boundary: its helpers are always-inline. GCC's -Wpsabi note
// that passing it differs between AVX and non-AVX code therefore does not apply; it is reported
// where the helpers are expanded, so the pragma stays on for the including file.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace mcb::v4 {

using V4d = double __attribute__((vector_size(32)));

MCB_KERNEL_INLINE V4d Load4(const double* p) {
  V4d v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
MCB_KERNEL_INLINE void Store4(double* p, const V4d& v) { __builtin_memcpy(p, &v, sizeof v); }

}  // namespace mcb::v4
