// The rail EKF's sensor error states (robots/rail/rail_error_states.h): Gauss-Markov states in
// travelled distance (Gelb 1974, 3.8), scalar updates as Thrun et al. (2005), Table 3.3.
#include "mcb/robots/rail/rail_error_states.h"

#include <algorithm>
#include <cmath>

#include "robots/rail/rail_error_states_n.h"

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

// The generic forms: the size known at run time, the inline templates of the header per size.
void RailPredictErrorStates(RailErrorStateBelief* b, double speed_mps, double dt_s, double a,
                            const RailProcessNoise& q, const double* r, const double* c) {
  switch (b->size) {
    case 2: return RailPredictErrorStatesN<2>(b, speed_mps, dt_s, a, q, r, c);
    case 3: return RailPredictErrorStatesN<3>(b, speed_mps, dt_s, a, q, r, c);
    case 4: return RailPredictErrorStatesN<4>(b, speed_mps, dt_s, a, q, r, c);
    case 5: return RailPredictErrorStatesN<5>(b, speed_mps, dt_s, a, q, r, c);
    case 6: return RailPredictErrorStatesN<6>(b, speed_mps, dt_s, a, q, r, c);
    case 7: return RailPredictErrorStatesN<7>(b, speed_mps, dt_s, a, q, r, c);
    default: return RailPredictErrorStatesN<RailErrorStateBelief::kMaxStates>(b, speed_mps, dt_s, a, q, r, c);
  }
}

UpdateResult RailUpdateErrorState(RailErrorStateBelief* b, const RailSensorModel& model,
                                  const RailReadingSpan& plausible, double z, double offset_m,
                                  double gate_chi2, int j, double c, double* nis) {
  switch (b->size) {
    case 2: return RailUpdateErrorStateN<2>(b, model, plausible, z, offset_m, gate_chi2, j, c, nis);
    case 3: return RailUpdateErrorStateN<3>(b, model, plausible, z, offset_m, gate_chi2, j, c, nis);
    case 4: return RailUpdateErrorStateN<4>(b, model, plausible, z, offset_m, gate_chi2, j, c, nis);
    case 5: return RailUpdateErrorStateN<5>(b, model, plausible, z, offset_m, gate_chi2, j, c, nis);
    case 6: return RailUpdateErrorStateN<6>(b, model, plausible, z, offset_m, gate_chi2, j, c, nis);
    case 7: return RailUpdateErrorStateN<7>(b, model, plausible, z, offset_m, gate_chi2, j, c, nis);
    default:
      return RailUpdateErrorStateN<RailErrorStateBelief::kMaxStates>(b, model, plausible, z, offset_m,
                                                                 gate_chi2, j, c, nis);
  }
}

}  // namespace mcb
