// Column sin/cos for the particle filter: the scalar core (fast_math_inline.h: Cephes sin.c
// polynomials, Moshier 1989, three-part Cody-Waite reduction) over a column, in the baseline and
// AVX2 and AVX-512 variants of simd_dispatch.h. Normals: core/ziggurat.cpp.
#include "mcb/robots/planar/fast_math.h"

#include "robots/planar/fast_math_inline.h"
#include "robots/planar/simd_kernels.h"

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
MCB_TARGET_AVX512 void SinCosAvx512(const double* a, double* s, double* c, std::size_t n) {
  SinCosColumn(a, s, c, n);
}
}  // namespace simd

void SinCos(const double* a, double* s, double* c, std::size_t n) {
  simd::Dispatch(simd::SinCosBaseline, simd::SinCosAvx2, simd::SinCosAvx512, a, s, c, n);
}

}  // namespace mcb
