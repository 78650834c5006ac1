#pragma once
// The rail robot's EKF. State [x, e]: position x (m from the wall) and the error e (m/s) of the
// modelled speed s (the motion model's prediction from the command):
//   kPosition (1 state, e = 0):  x <- x + s dt,              P <- P + q dt
//   kPositionVelocity (2 states, e a Gauss-Markov process with time constant tau):
//            x <- x + (s + c e) dt, e <- a e, a = exp(-dt/tau), F = [1 c dt; 0 a],
//            P <- F P F' + diag((q_w + q_m |s|) dt, sigma_e^2 (1 - a^2))
//            c = s with speed-proportional drift (e the relative speed error), else c = 1 (e the
//            speed error in m/s); rail_models.h
//   update   H = [h'(x'), 0], S = H P H' + R, v = z - h(x'), v^2/S > gate -> rejected, else
//            K = P H'/S, state += K v, P <- (I - K H) P   (Thrun et al., "Probabilistic
//            Robotics" (2005), Table 3.3)
// where x' = x - offset is the position `delay` seconds ago (sensor delay compensation).
// The velocity (speed-error) state follows the measured drift of the training run: its speed
// error is correlated over seconds (Var[drift(T)]/T grows 10x from 1 to 50 steps).
#include <algorithm>
#include <cmath>

#include "mcb/robots/rail/rail_sensor_model.h"

namespace mcb {

struct RailBelief {
  double x_m = 1.5;
  double e_mps = 0.0;                  // speed error (kPositionVelocity only; relative when
                                       // RailProcessNoise::proportional, then not in m/s)
  double P_m2 = 4.0;                   // P00 = Var[x]
  double P01 = 0.0, P11 = 0.0;         // Cov[x, e], Var[e]
};

struct RailProcessNoise {
  bool velocity_state = false;
  double q_m2_per_s = 1e-4;            // position random walk (1 state) or q_w (2 states)
  double q_m2_per_m = 0.0;             // 2 states: white position variance per metre driven
  bool proportional = false;           // 2 states: speed error = s e (c = s), else e (c = 1)
  double tau_s = 5.0, sigma_e_mps = 0.0;
  double x_min_m = -1e9;               // the wall stop: the belief's mean is kept >= this
  double x_max_m = 1e9;                // the far end: ... and <= this
};

// kImplausible: the reading is outside the sensor's output span (RailSensorModel::Plausible).
enum class UpdateResult { kAccepted, kRejected, kOutOfRange, kImplausible };

// RailPredict with the velocity state's decay a = exp(-dt_s / q.tau_s) given (a profile's
// steps precompute it once for every trial: RailEkfEstimator); unused with one state.
inline void RailPredictDecayed(RailBelief* b, double speed_mps, double dt_s, double a,
                               const RailProcessNoise& q) {
  if (!q.velocity_state) {
    b->x_m = std::clamp(b->x_m + speed_mps * dt_s, q.x_min_m, q.x_max_m);
    b->P_m2 += q.q_m2_per_s * dt_s;
    return;
  }
  // Projection onto the constraint x >= wall stop (Simon, "Kalman filtering with state
  // constraints: a survey", IET Control Theory Appl. 4(8), 2010, estimate projection).
  // At the stop the speed mismatch is the stop's, not a speed error: e is reset there.
  const double c = q.proportional ? speed_mps : 1.0;
  b->x_m += (speed_mps + c * b->e_mps) * dt_s;
  b->e_mps *= a;
  if (b->x_m < q.x_min_m || b->x_m > q.x_max_m) {
    b->x_m = std::clamp(b->x_m, q.x_min_m, q.x_max_m);
    b->e_mps = 0.0;
  }
  // F P F' with F = [1 c dt; 0 a].
  const double cdt = c * dt_s;
  const double p00 = b->P_m2 + 2 * cdt * b->P01 + cdt * cdt * b->P11;
  const double p01 = a * (b->P01 + cdt * b->P11);
  const double p11 = a * a * b->P11;
  b->P_m2 = p00 + (q.q_m2_per_s + q.q_m2_per_m * std::abs(speed_mps)) * dt_s;
  b->P01 = p01;
  b->P11 = p11 + q.sigma_e_mps * q.sigma_e_mps * (1 - a * a);
}

inline void RailPredict(RailBelief* b, double speed_mps, double dt_s, const RailProcessNoise& q) {
  RailPredictDecayed(b, speed_mps, dt_s, q.velocity_state ? std::exp(-dt_s / q.tau_s) : 1.0, q);
}

// A sensor is used while the belief may be inside its usable range: x' within the range widened
// by 0.25 m for the (near-linear) sonar curves, whose usable range ends only where the
// calibration data ends, and by min(0.25 m, 3 sqrt(P)) for the non-monotonic IR curves, so that
// a belief drifting past a range end is still corrected.
inline double RangeMargin(const RailBelief& b, const RailSensorModel& m) {
  return m.curve == RailCurve::kPolynomial ? 0.25 : std::min(0.25, 3.0 * std::sqrt(b.P_m2));
}

// One scalar EKF update with reading z of `model`; offset_m = x(t) - x(t - delay). On
// acceptance *nis = v^2 / S. Readings that are not finite or whose evaluation point is outside
// the usable range are kOutOfRange (ignored, not counted as rejections).
// var_scale multiplies the reading's variance sigma^2 (sensor_correlation, rail_trial.h).
UpdateResult RailUpdate(RailBelief* b, const RailSensorModel& model, double z, double offset_m,
                        double gate_chi2, double* nis, double var_scale = 1.0);
// The same with the model's plausible span given (model.PlausibleSpan(), computed once per
// sensor instead of per reading): the same result. Inline: the EKF runs it per reading.
inline UpdateResult RailUpdate(RailBelief* b, const RailSensorModel& model,
                               const RailReadingSpan& plausible, double z, double offset_m,
                               double gate_chi2, double* nis, double var_scale) {
  const double xe = b->x_m - offset_m;
  if (!std::isfinite(z) || !model.InRange(xe, RangeMargin(*b, model))) return UpdateResult::kOutOfRange;
  if (!plausible.Contains(z)) return UpdateResult::kImplausible;
  const double H = model.JacobianX(xe);
  const double sigma = model.Sigma(xe);
  const double S = H * b->P_m2 * H + sigma * sigma * var_scale;
  const double v = z - model.Predict(xe);
  const double d2 = v * v / S;
  if (!(d2 <= gate_chi2)) return UpdateResult::kRejected;
  const double K0 = b->P_m2 * H / S, K1 = b->P01 * H / S;
  b->x_m += K0 * v;
  b->e_mps += K1 * v;
  // (I - K H) P with H = [H 0].
  const double p00 = b->P_m2, p01 = b->P01;
  b->P_m2 = (1.0 - K0 * H) * p00;
  b->P01 = (1.0 - K0 * H) * p01;
  b->P11 -= K1 * H * p01;
  *nis = d2;
  return UpdateResult::kAccepted;
}

// The report's BLUE fusion (ENMT482 report, Eq. 2 and Appendix 1.4): each reading is inverted
// by one linearisation at the prior, x_i = x' + (z - h(x'))/h'(x'), var_i = sigma^2 / h'^2,
// readings with (x_i - x')^2 / (P + var_i) > gate are dropped (its feasibility check), the rest
// are averaged with weights 1/var_i and the average updates the filter with H = 1.
struct BlueAccumulator {
  double sum_w = 0.0, sum_wx = 0.0;
  int used = 0, rejected = 0, implausible = 0;
  unsigned accepted_mask = 0;  // bit i: the i-th Add() call was fused
  int calls = 0;
  // Adds one reading (see above); out-of-range readings are ignored.
  UpdateResult Add(const RailBelief& b, const RailSensorModel& model, double z, double offset_m,
           double gate_chi2);
  // Applies the fused reading; false when nothing was fused (or it was gated out).
  bool Apply(RailBelief* b, double gate_chi2, double* nis) const;
};

}  // namespace mcb
