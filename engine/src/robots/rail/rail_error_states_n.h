#pragma once
// The rail EKF's error-state predict and update (robots/rail/rail_error_states.h) for a state of
// kN entries known at compile time, always inline: the generic functions call them per size, and
// the EKF's default path (two states and one or two error states) and the correlated world's
// bound compile them into their dispatched variants (core/simd_dispatch.h).
#include <algorithm>
#include <array>
#include <cmath>

#include "core/simd_dispatch.h"
#include "core/v4d.h"  // V4d, Load4, Store4 (and the -Wpsabi pragma for V4d's helpers)
#include "mcb/robots/rail/rail_error_states.h"

namespace mcb {

namespace rail_detail {
// Four doubles as one vector (core/v4d.h): element-wise IEEE operations, the same per element as
// the scalar ones; two SSE2 operations on baseline x86-64, one AVX operation where the caller is
// compiled for AVX2 (the rail EKF's and bound's dispatched variants: core/simd_dispatch.h). The
// updates below run over a row's entries four at a time.
using v4::V4d;
using v4::Load4;
using v4::Store4;
}  // namespace rail_detail

// The same predict and update for a state of kN = b->size entries known at compile time, inline:
// the EKF's default path (two states and one or two error states) calls them per step and
// reading. The arithmetic is the generic functions' (which call these), entry for entry: P is
// kept symmetric (P[i][k] and P[k][i] written the same value), so the column P H' is read along
// rows (P[i][0] = P[0][i]) and the update P <- P - P H' H P / S runs over whole rows, which the
// compiler vectorises; PHt[i] PHt[k] is the same product in either order.
template <int kN>
MCB_KERNEL_INLINE void RailPredictErrorStatesN(RailErrorStateBelief* b, double speed_mps, double dt_s,
                                    double a, const RailProcessNoise& q, const double* r,
                                    const double* c) {
  static_assert(kN >= 2 && kN <= RailErrorStateBelief::kMaxStates);
  auto& P = b->P;
  // Rows of x and e against the error states: F_xe [P_xb; P_eb] diag(r), from the old P.
  const double cv = !q.velocity_state ? 0.0 : (q.proportional ? speed_mps : 1.0);
  const double cdt = cv * dt_s, ae = q.velocity_state ? a : 1.0;
  for (int j = 2; j < kN; ++j) {
    const double rj = r[j - 2];
    const double p0 = P[0][j], p1 = P[1][j];
    P[0][j] = P[j][0] = (p0 + cdt * p1) * rj;
    P[1][j] = P[j][1] = ae * p1 * rj;
    b->mean[j] *= rj;
    for (int i = 2; i <= j; ++i) {
      const double v = r[i - 2] * rj * P[i][j] + (i == j ? c[j - 2] * (1.0 - rj * rj) : 0.0);
      P[i][j] = P[j][i] = v;
    }
  }
  // The [x, e] block (and the mean of x, e) exactly as the two-state filter.
  RailBelief xe;
  xe.x_m = b->mean[0];
  xe.e_mps = b->mean[1];
  xe.P_m2 = P[0][0];
  xe.P01 = P[0][1];
  xe.P11 = P[1][1];
  RailPredictDecayed(&xe, speed_mps, dt_s, a, q);
  b->mean[0] = xe.x_m;
  b->mean[1] = xe.e_mps;
  P[0][0] = xe.P_m2;
  P[0][1] = P[1][0] = xe.P01;
  P[1][1] = xe.P11;
}

template <int kN>
MCB_KERNEL_INLINE UpdateResult RailUpdateErrorStateN(RailErrorStateBelief* b, const RailSensorModel& model,
                                          const RailReadingSpan& plausible, double z,
                                          double offset_m, double gate_chi2, int j, double c,
                                          double* nis) {
  static_assert(kN >= 2 && kN <= RailErrorStateBelief::kMaxStates);
  auto& P = b->P;
  const double xe = b->mean[0] - offset_m;
  const double margin =
      model.curve == RailCurve::kPolynomial ? 0.25 : std::min(0.25, 3.0 * std::sqrt(P[0][0]));
  if (!std::isfinite(z) || !model.InRange(xe, margin)) return UpdateResult::kOutOfRange;
  if (!plausible.Contains(z)) return UpdateResult::kImplausible;
  const double H0 = model.JacobianX(xe);
  const double sigma = model.Sigma(xe);
  const bool has_state = j >= 0 && 2 + j < kN;
  const int jb = has_state ? 2 + j : 0;
  // P H' (H has entries at 0 and jb), four entries at a time (kW groups; the rows have
  // kMaxStates >= 4 kW entries, those past kN are never read into the first kN).
  using rail_detail::Load4;
  using rail_detail::Store4;
  constexpr int kW = (kN + 3) / 4;
  static_assert(4 * kW <= RailErrorStateBelief::kMaxStates);
  alignas(32) std::array<double, 4 * kW> PHt;
  if (has_state) {
    const double* rb = P[static_cast<std::size_t>(jb)].data();
    for (int w = 0; w < kW; ++w)
      Store4(&PHt[4 * w], Load4(&P[0][4 * w]) * H0 + Load4(rb + 4 * w) * sigma);
  } else {
    for (int w = 0; w < kW; ++w) Store4(&PHt[4 * w], Load4(&P[0][4 * w]) * H0 + 0.0);
  }
  const double R = sigma * sigma * (has_state ? 1.0 - c : 1.0);
  const double S = H0 * PHt[0] + (has_state ? sigma * PHt[jb] : 0.0) + R;
  const double v = z - model.Predict(xe) - (has_state ? sigma * b->mean[jb] : 0.0);
  const double d2 = v * v / S;
  if (!(d2 <= gate_chi2)) return UpdateResult::kRejected;
  for (int i = 0; i < kN; ++i) b->mean[i] += PHt[i] / S * v;
  for (int i = 0; i < kN; ++i) {
    const double pi = PHt[i];
    for (int w = 0; w < kW; ++w) {
      double* row = &P[i][4 * w];
      Store4(row, Load4(row) - pi * Load4(&PHt[4 * w]) / S);
    }
  }
  *nis = d2;
  return UpdateResult::kAccepted;
}

}  // namespace mcb
