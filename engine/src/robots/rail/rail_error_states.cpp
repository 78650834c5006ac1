// The rail EKF's sensor error states (robots/rail/rail_error_states.h): Gauss-Markov states in
// travelled distance (Gelb 1974, 3.8), scalar updates as Thrun et al. (2005), Table 3.3.
#include "mcb/robots/rail/rail_error_states.h"

#include <algorithm>
#include <cmath>

namespace mcb {

RailErrorStateBelief AugmentRailBelief(const RailBelief& b, const double* c, int m) {
  RailErrorStateBelief a;
  a.size = 2 + m;
  a.mean[0] = b.x_m;
  a.mean[1] = b.e_mps;
  a.P[0][0] = b.P_m2;
  a.P[0][1] = a.P[1][0] = b.P01;
  a.P[1][1] = b.P11;
  for (int j = 0; j < m; ++j) a.P[2 + j][2 + j] = c[j];
  return a;
}

RailBelief RailBeliefOf(const RailErrorStateBelief& a) {
  RailBelief b;
  b.x_m = a.mean[0];
  b.e_mps = a.mean[1];
  b.P_m2 = a.P[0][0];
  b.P01 = a.P[0][1];
  b.P11 = a.P[1][1];
  return b;
}

// The state's size is a template argument below so that the loops are unrolled: the same
// arithmetic in the same order for every size (RailErrorStates tests compare with the two-state
// filter).
namespace {

template <int kN>
void PredictErrorStatesN(RailErrorStateBelief* b, double speed_mps, double dt_s, double a,
                            const RailProcessNoise& q, const double* r, const double* c) {
  // The [x, e] block (and the mean of x, e) exactly as the two-state filter.
  RailBelief xe = RailBeliefOf(*b);
  RailPredictDecayed(&xe, speed_mps, dt_s, a, q);
  constexpr int n = kN;
  // Rows of x and e against the error states: F_xe [P_xb; P_eb] diag(r).
  const double cv = !q.velocity_state ? 0.0 : (q.proportional ? speed_mps : 1.0);
  const double cdt = cv * dt_s, ae = q.velocity_state ? a : 1.0;
  for (int j = 2; j < n; ++j) {
    const double rj = r[j - 2];
    const double p0 = b->P[0][j], p1 = b->P[1][j];
    b->P[0][j] = b->P[j][0] = (p0 + cdt * p1) * rj;
    b->P[1][j] = b->P[j][1] = ae * p1 * rj;
    b->mean[j] *= rj;
    for (int i = 2; i <= j; ++i) {
      const double v = r[i - 2] * rj * b->P[i][j] + (i == j ? c[j - 2] * (1.0 - rj * rj) : 0.0);
      b->P[i][j] = b->P[j][i] = v;
    }
  }
  b->mean[0] = xe.x_m;
  b->mean[1] = xe.e_mps;
  b->P[0][0] = xe.P_m2;
  b->P[0][1] = b->P[1][0] = xe.P01;
  b->P[1][1] = xe.P11;
}

template <int kN>
UpdateResult UpdateErrorStateN(RailErrorStateBelief* b, const RailSensorModel& model,
                                  const RailReadingSpan& plausible, double z, double offset_m,
                                  double gate_chi2, int j, double c, double* nis) {
  const double xe = b->mean[0] - offset_m;
  const double margin =
      model.curve == RailCurve::kPolynomial ? 0.25 : std::min(0.25, 3.0 * std::sqrt(b->P[0][0]));
  if (!std::isfinite(z) || !model.InRange(xe, margin)) return UpdateResult::kOutOfRange;
  if (!plausible.Contains(z)) return UpdateResult::kImplausible;
  constexpr int n = kN;
  const double H0 = model.JacobianX(xe);
  const double sigma = model.Sigma(xe);
  const int jb = j >= 0 ? 2 + j : -1;
  const double Hb = jb >= 0 ? sigma : 0.0;
  // P H' (H has entries at 0 and jb).
  std::array<double, kN> PHt;  // every entry written below
  for (int i = 0; i < n; ++i) PHt[i] = b->P[i][0] * H0 + (jb >= 0 ? b->P[i][jb] * Hb : 0.0);
  const double R = sigma * sigma * (jb >= 0 ? 1.0 - c : 1.0);
  const double S = H0 * PHt[0] + (jb >= 0 ? Hb * PHt[jb] : 0.0) + R;
  const double v = z - model.Predict(xe) - (jb >= 0 ? sigma * b->mean[jb] : 0.0);
  const double d2 = v * v / S;
  if (!(d2 <= gate_chi2)) return UpdateResult::kRejected;
  for (int i = 0; i < n; ++i) b->mean[i] += PHt[i] / S * v;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k <= i; ++k) {
      const double p = b->P[i][k] - PHt[i] * PHt[k] / S;
      b->P[i][k] = b->P[k][i] = p;
    }
  *nis = d2;
  return UpdateResult::kAccepted;
}

}  // namespace

void RailPredictErrorStates(RailErrorStateBelief* b, double speed_mps, double dt_s, double a,
                            const RailProcessNoise& q, const double* r, const double* c) {
  switch (b->size) {
    case 2: return PredictErrorStatesN<2>(b, speed_mps, dt_s, a, q, r, c);
    case 3: return PredictErrorStatesN<3>(b, speed_mps, dt_s, a, q, r, c);
    case 4: return PredictErrorStatesN<4>(b, speed_mps, dt_s, a, q, r, c);
    case 5: return PredictErrorStatesN<5>(b, speed_mps, dt_s, a, q, r, c);
    case 6: return PredictErrorStatesN<6>(b, speed_mps, dt_s, a, q, r, c);
    case 7: return PredictErrorStatesN<7>(b, speed_mps, dt_s, a, q, r, c);
    default: return PredictErrorStatesN<RailErrorStateBelief::kMaxStates>(b, speed_mps, dt_s, a, q, r, c);
  }
}

UpdateResult RailUpdateErrorState(RailErrorStateBelief* b, const RailSensorModel& model,
                                  const RailReadingSpan& plausible, double z, double offset_m,
                                  double gate_chi2, int j, double c, double* nis) {
  switch (b->size) {
    case 2: return UpdateErrorStateN<2>(b, model, plausible, z, offset_m, gate_chi2, j, c, nis);
    case 3: return UpdateErrorStateN<3>(b, model, plausible, z, offset_m, gate_chi2, j, c, nis);
    case 4: return UpdateErrorStateN<4>(b, model, plausible, z, offset_m, gate_chi2, j, c, nis);
    case 5: return UpdateErrorStateN<5>(b, model, plausible, z, offset_m, gate_chi2, j, c, nis);
    case 6: return UpdateErrorStateN<6>(b, model, plausible, z, offset_m, gate_chi2, j, c, nis);
    case 7: return UpdateErrorStateN<7>(b, model, plausible, z, offset_m, gate_chi2, j, c, nis);
    default:
      return UpdateErrorStateN<RailErrorStateBelief::kMaxStates>(b, model, plausible, z, offset_m,
                                                                 gate_chi2, j, c, nis);
  }
}

}  // namespace mcb
