#pragma once
// The particle filter's hot-loop math: sin/cos of a column of angles (and, from
// mcb/core/ziggurat.h, standard normals),
// written as plain arithmetic loops that the compiler vectorises. Deterministic: IEEE double
// arithmetic only (no libm, no FMA contraction under ISO C++ flags), so results are identical on
// every x86-64 CPU and thread count; they differ from libm's sin/cos by at most a few ulp.
#include <cstddef>

#include "mcb/core/random.h"
#include "mcb/core/ziggurat.h"  // FillStandardNormal, the normals beside these

namespace mcb {

// s[i] = sin(a[i]), c[i] = cos(a[i]); |a| up to ~1e6 rad keeps full accuracy (Cody-Waite
// reduction by pi/2, Cephes minimax polynomials on [-pi/4, pi/4]).
void SinCos(const double* a, double* s, double* c, std::size_t n);

}  // namespace mcb
