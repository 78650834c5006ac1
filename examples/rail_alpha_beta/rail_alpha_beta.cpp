// rail-alpha-beta: an alpha-beta (g-h) filter on one rail sensor, the smallest useful plugin.
//
// State: position x (m) and a speed correction b (m/s) on top of the fitted motion model's
// speed (use_model_speed, the default), or the speed v itself (use_model_speed false).
//   predict:  x- = x + u dt,   u = model_speed + b   (or u = v)
//   reading:  z_x = h^-1(z) by Newton's method on the host's fitted h(x), from x- (the reading
//             reports the position delay_s ago, so it is compared with x- - u delay_s)
//   update:   r = z_x - (x- - u delay_s);  x = x- + alpha r;  b (or v) += (beta / dt) r
// (Brookner, "Tracking and Kalman Filtering Made Easy", 1998, ch. 1: the g-h filter.)
//
// Covariance: the fixed-gain filter's position error variance, propagated under the scenario's
// fitted random walk q (m^2/s) and the sensor's position noise R = (sigma(x) / |h'(x)|)^2:
//   P- = P + q dt,   P = (1 - alpha)^2 P- + alpha^2 R   (Joseph form with the fixed gain alpha)
// so NEES is meaningful. A reading with r^2 > gate_sigma^2 (P- + R) is rejected (outlier);
// its NIS r^2 / (P- + R) is reported for accepted readings. Velocity errors are not modelled
// (the belief's covariance has Var[x] only; the host scores the position).
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "mcbench/estimator_plugin.hpp"

namespace {

namespace mp = mcbench::plugin;

const char* const kSensorNames[] = {"sonar1", "sonar2", "ir1", "ir2", "ir3", "ir4", nullptr};

enum ParamIndex : std::uint32_t { kSensor, kAlpha, kBeta, kGateSigma, kUseModelSpeed };
const mcb_param_def kParams[] = {
    mp::Enum("sensor", kSensorNames, 0, "the one sensor the filter reads"),
    mp::Double("alpha", 0.3, 0.001, 1.0, "", "position gain (g) per reading"),
    mp::Double("beta", 0.02, 0.0, 1.0, "", "speed gain (h): speed += beta / dt * residual"),
    mp::Double("gate_sigma", 3.0, 0.5, 100.0, "", "reject readings beyond this many sigma"),
    mp::Bool("use_model_speed", true,
             "predict with the fitted motion model's speed plus an estimated correction"),
};

constexpr int kNewtonIterations = 12;

class RailAlphaBeta {
 public:
  explicit RailAlphaBeta(const mcb_create_args& args)
      : host_(args.host), models_(args.rail != nullptr ? args.rail->models : nullptr) {
    if (args.rail == nullptr) throw std::invalid_argument("rail-alpha-beta: no rail scenario");
    const mp::Params params(args);
    sensor_ = params.Enum(kSensor);
    alpha_ = params.Double(kAlpha);
    beta_ = params.Double(kBeta);
    gate_sigma_ = params.Double(kGateSigma);
    use_model_speed_ = params.Bool(kUseModelSpeed);
    if (sensor_ < 0 || sensor_ >= MCB_RAIL_SENSOR_COUNT) throw std::invalid_argument("bad sensor");
    const mcb_rail_sensor_info& info = args.rail->sensors[sensor_];
    if (info.usable == 0) {
      throw std::invalid_argument(std::string("rail-alpha-beta: sensor ") + kSensorNames[sensor_] +
                                  " has no usable range in this scenario's models");
    }
    x_lo_m_ = info.x_lo_m;
    x_hi_m_ = info.x_hi_m;
    delay_s_ = info.delay_s;
    q_m2_per_s_ = args.rail->motion_q_m2_per_s;
    wall_x_m_ = args.rail->wall_x_m;
    end_x_m_ = args.rail->end_x_m;
    x_m_ = args.rail->init_x_m;
    p_m2_ = args.rail->init_sigma_m * args.rail->init_sigma_m;
  }

  void Step(const mcb_rail_step& step, mcb_belief* belief) {
    const double u_mps = use_model_speed_ ? step.model_speed_mps + speed_mps_ : speed_mps_;
    const double x_free_m = x_m_ + u_mps * step.dt_s;
    x_m_ = std::fmin(std::fmax(x_free_m, wall_x_m_), end_x_m_);
    // At a stop the commanded motion goes nowhere: that is not a speed error to learn.
    if (x_m_ != x_free_m) speed_mps_ = 0.0;
    p_m2_ += q_m2_per_s_ * step.dt_s;

    belief->measurements_used = 0;
    belief->measurements_rejected = 0;
    const double z = step.readings[sensor_];
    if (!std::isnan(z)) {
      double z_x_m = 0.0, r_m2 = 0.0;
      if (!InvertReading(z, x_m_, &z_x_m, &r_m2)) {
        belief->measurements_rejected = 1;
      } else {
        const double residual_m = z_x_m - (x_m_ - u_mps * delay_s_);
        const double s_m2 = p_m2_ + r_m2;
        const double nis = residual_m * residual_m / s_m2;
        if (nis > gate_sigma_ * gate_sigma_) {
          belief->measurements_rejected = 1;
        } else {
          x_m_ += alpha_ * residual_m;
          if (step.dt_s > 0.0) speed_mps_ += beta_ / step.dt_s * residual_m;
          p_m2_ = (1.0 - alpha_) * (1.0 - alpha_) * p_m2_ + alpha_ * alpha_ * r_m2;
          belief->measurements_used = 1;
          belief->nis = nis;
          belief->nis_dof = 1;
        }
      }
    }

    belief->mean[0] = x_m_;
    belief->mean[1] = use_model_speed_ ? step.model_speed_mps + speed_mps_ : speed_mps_;
    belief->mean[2] = 0.0;
    for (double& c : belief->covariance) c = 0.0;
    belief->covariance[0] = p_m2_;
    belief->particles = 0;
  }

 private:
  // Solves h(x) = z for x by Newton's method from x0, within the sensor's usable range. False
  // when it does not converge to a position inside [x_lo, x_hi] (the reading is then ignored).
  // On success *x_m is the position and *r_m2 its variance (sigma(x) / |h'(x)|)^2.
  bool InvertReading(double z, double x0_m, double* x_m, double* r_m2) const {
    double x = Clamp(x0_m);
    for (int i = 0; i < kNewtonIterations; ++i) {
      const mp::RailSensorValue v = mp::EvalRailSensor(host_, models_, sensor_, x);
      if (!(std::fabs(v.dh_dx) > 1e-9)) return false;
      const double x_next = Clamp(x - (v.h - z) / v.dh_dx);
      const bool converged = std::fabs(x_next - x) < 1e-6;
      x = x_next;
      if (converged) break;
    }
    const mp::RailSensorValue at = mp::EvalRailSensor(host_, models_, sensor_, x);
    // Not on the curve within the usable range (a reading from outside it, or no convergence).
    if (!(std::fabs(at.h - z) <= 0.5 * at.sigma) || !(std::fabs(at.dh_dx) > 1e-9)) return false;
    *x_m = x;
    *r_m2 = (at.sigma / at.dh_dx) * (at.sigma / at.dh_dx);
    return std::isfinite(*r_m2) && *r_m2 > 0.0;
  }
  double Clamp(double x_m) const { return std::fmin(std::fmax(x_m, x_lo_m_), x_hi_m_); }

  const mcb_host_api* host_;
  const void* models_;  // the host's fitted sensor models (lives as long as the trial)
  int sensor_ = 0;
  double alpha_ = 0.3, beta_ = 0.02, gate_sigma_ = 3.0;
  bool use_model_speed_ = true;
  double x_lo_m_ = 0.0, x_hi_m_ = 0.0, delay_s_ = 0.0, q_m2_per_s_ = 0.0;
  double wall_x_m_ = 0.0, end_x_m_ = 0.0;  // the rail's stops: the position stays in between
  double x_m_ = 0.0, p_m2_ = 0.0;
  double speed_mps_ = 0.0;  // the correction b, or the speed v (see the top of this file)
};

}  // namespace

MCB_PLUGIN_ENTRY(host, registrar, abi, err) {
  return mp::RegisterEstimators(
      host, registrar, abi, err,
      {mp::MakeEstimatorDef<RailAlphaBeta>(
          "rail-alpha-beta", "alpha-beta filter on one rail sensor (example plugin)", kParams)});
}
