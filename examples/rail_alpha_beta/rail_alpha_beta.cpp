// rail-alpha-beta: an alpha-beta (g-h) filter on one rail sensor, the smallest useful plugin.
//
// State: position x (m) and a speed correction b (m/s) on top of the fitted motion model's
// speed (use_model_speed, the default), or the speed v itself (use_model_speed false).
//   predict:  x- = x + u dt,   u = model_speed + b   (or u = v),  x- kept between the rail's
//             stops (wall_x_m, end_x_m; at a stop b (or v) is reset: the stop is no speed error)
//   reading:  it reports the position delay_s ago, x_s = x- - (the prediction's displacement
//             over the last delay_s); z_x = h^-1(z) by Newton's method on the host's fitted h(x)
//             from x_s. Used only while x_s is within the usable range widened by a margin;
//             readings outside h's span over the usable range +- 4 sigma are implausible.
//   update:   r = z_x - x_s;  x = x- + alpha r;  b (or v) += (beta / dt) r
// (Brookner, "Tracking and Kalman Filtering Made Easy", 1998, ch. 1: the g-h filter.)
//
// Covariance: the fixed-gain filter's position error variance, propagated under the scenario's
// fitted random walk q (m^2/s) and the sensor's position noise R = (sigma(x) / |h'(x)|)^2:
//   P- = P + q dt,   P = (1 - alpha)^2 P- + alpha^2 R   (Joseph form with the fixed gain alpha)
// so NEES is meaningful. A reading with r^2 > gate_sigma^2 (P- + R) is rejected (outlier);
// its NIS r^2 / (P- + R) is reported for accepted readings. After kLockoutSteps rejected
// readings in a row each further one doubles P, so a belief that lost the truth reopens its
// gate. Velocity errors are not modelled (the belief's covariance has Var[x] only; the host
// scores the position). At a standstill (the model's speed 0 over the last interval) the belief
// is held: no motion, and readings of the unchanged position are no new information.
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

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
constexpr int kLockoutSteps = 5;         // gated readings in a row before P is widened...
constexpr double kLockoutInflation = 2;  // ...by this factor per further step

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
    const mp::RailSensorValue a = mp::EvalRailSensor(host_, models_, sensor_, x_lo_m_);
    const mp::RailSensorValue b = mp::EvalRailSensor(host_, models_, sensor_, x_hi_m_);
    const double pad = 4.0 * std::fmax(a.sigma, b.sigma);
    z_lo_ = std::fmin(a.h, b.h) - pad;
    z_hi_ = std::fmax(a.h, b.h) + pad;
    x_m_ = args.rail->init_x_m;
    p_m2_ = args.rail->init_sigma_m * args.rail->init_sigma_m;
  }

  void Step(const mcb_rail_step& step, mcb_belief* belief) {
    // At a standstill (the model's speed 0 over the last interval) the robot does not move and
    // each reading repeats the error of the one taken on arrival (the sensors' error is
    // correlated over position): hold the belief, as the built-in EKF does (hold_at_rest).
    const bool at_rest = started_ && last_model_speed_mps_ == 0.0;
    started_ = true;
    last_model_speed_mps_ = step.model_speed_mps;
    if (at_rest) {
      history_.push_back({step.time_s, moved_m_});
      belief->measurements_used = 0;
      belief->measurements_rejected = 0;
      Report(step, belief);
      return;
    }
    const double u_mps = use_model_speed_ ? step.model_speed_mps + speed_mps_ : speed_mps_;
    const double x_before_m = x_m_;
    const double x_free_m = x_m_ + u_mps * step.dt_s;
    x_m_ = std::fmin(std::fmax(x_free_m, wall_x_m_), end_x_m_);
    // At a stop the commanded motion goes nowhere: that is not a speed error to learn.
    if (x_m_ != x_free_m) speed_mps_ = 0.0;
    p_m2_ += q_m2_per_s_ * step.dt_s;
    moved_m_ += x_m_ - x_before_m;
    history_.push_back({step.time_s, moved_m_});
    const double x_seen_m = x_m_ - MovedSince(step.time_s - delay_s_);  // what the reading sees

    belief->measurements_used = 0;
    belief->measurements_rejected = 0;
    const double z = step.readings[sensor_];
    // The sensor is used while the belief may be inside its usable range, widened so that a
    // belief drifting past a range end is still corrected: by 0.25 m for the near-linear sonars
    // (their range ends where the calibration data ends), by up to 3 sigma for the IR curves.
    // Other readings carry no information about this belief: ignored, not rejected.
    const double margin_m = sensor_ <= 1 ? 0.25 : std::fmin(0.25, 3.0 * std::sqrt(p_m2_));
    if (!std::isnan(z) && x_seen_m >= x_lo_m_ - margin_m && x_seen_m <= x_hi_m_ + margin_m) {
      double z_x_m = 0.0, r_m2 = 0.0;
      double nis = std::numeric_limits<double>::infinity();  // a reading it cannot place: gated
      double residual_m = 0.0;
      const bool plausible = Plausible(z);
      if (plausible && InvertReading(z, x_seen_m, margin_m, &z_x_m, &r_m2)) {
        residual_m = z_x_m - x_seen_m;
        nis = residual_m * residual_m / (p_m2_ + r_m2);  // the gate uses the predicted P
      }
      if (!plausible) {  // no echo, a saturated IR: no position in it, not a lock-out sign
        belief->measurements_rejected = 1;
      } else if (nis > gate_sigma_ * gate_sigma_) {
        belief->measurements_rejected = 1;
        // Lock-out recovery: kLockoutSteps gated readings in a row (by chance about once a run
        // at a 20% outlier rate) mean P is too small for the truth: each further one widens it
        // until the gate reopens.
        if (++gated_run_ >= kLockoutSteps) p_m2_ *= kLockoutInflation;
      } else {
        x_m_ += alpha_ * residual_m;
        if (step.dt_s > 0.0) speed_mps_ += beta_ / step.dt_s * residual_m;
        p_m2_ = (1.0 - alpha_) * (1.0 - alpha_) * p_m2_ + alpha_ * alpha_ * r_m2;
        belief->measurements_used = 1;
        belief->nis = nis;
        belief->nis_dof = 1;
        gated_run_ = 0;
      }
    }

    Report(step, belief);
  }

 private:
  void Report(const mcb_rail_step& step, mcb_belief* belief) const {
    belief->mean[0] = x_m_;
    belief->mean[1] = use_model_speed_ ? step.model_speed_mps + speed_mps_ : speed_mps_;
    belief->mean[2] = 0.0;
    for (double& c : belief->covariance) c = 0.0;
    belief->covariance[0] = p_m2_;
    belief->particles = 0;
  }

  // Solves h(x) = z for x by Newton's method from x0 over the usable range widened by margin
  // (and within the rail's stops); a reading past an end of that span is placed by the linear
  // extrapolation of h from the end (so that the gate, not the solver, judges it). On success
  // *x_m is the position and *r_m2 its variance (sigma(x) / |h'(x)|)^2.
  bool InvertReading(double z, double x0_m, double margin_m, double* x_m, double* r_m2) const {
    const double lo = std::fmax(x_lo_m_ - margin_m, wall_x_m_);
    const double hi = std::fmin(x_hi_m_ + margin_m, end_x_m_);
    double x = std::fmin(std::fmax(x0_m, lo), hi);
    for (int i = 0; i < kNewtonIterations; ++i) {
      const mp::RailSensorValue v = mp::EvalRailSensor(host_, models_, sensor_, x);
      if (!(std::fabs(v.dh_dx) > 1e-9)) return false;
      const double x_next = x - (v.h - z) / v.dh_dx;
      const double x_in = std::fmin(std::fmax(x_next, lo), hi);
      if (x_in != x_next && x_in == x) break;  // stuck at an end: extrapolate from there
      const bool converged = std::fabs(x_in - x) < 1e-6;
      x = x_in;
      if (converged) break;
    }
    const mp::RailSensorValue at = mp::EvalRailSensor(host_, models_, sensor_, x);
    if (!(std::fabs(at.dh_dx) > 1e-9)) return false;
    *x_m = x - (at.h - z) / at.dh_dx;
    *r_m2 = (at.sigma / at.dh_dx) * (at.sigma / at.dh_dx);
    return std::isfinite(*x_m) && std::isfinite(*r_m2) && *r_m2 > 0.0;
  }
  // How far the prediction moved the robot since time t (0 for t at or after this step):
  // the position the reading reports is x minus that (linear between steps).
  double MovedSince(double t_s) {
    while (history_.size() >= 2 && history_[1].first <= t_s) history_.pop_front();
    if (history_.empty()) return 0.0;
    const auto [t0, d0] = history_.front();
    if (t_s <= t0 || history_.size() == 1) return moved_m_ - d0;
    const auto [t1, d1] = history_[1];
    return moved_m_ - (d0 + (d1 - d0) * (t_s - t0) / (t1 - t0));
  }
  // A reading is plausible within 4 sigma of h over the usable range (the host's rule); others
  // (sonar1's 0.01 m and 8 m no-echo values, a saturated IR) carry no position information.
  bool Plausible(double z) const { return z >= z_lo_ && z <= z_hi_; }

  const mcb_host_api* host_;
  const void* models_;  // the host's fitted sensor models (lives as long as the trial)
  int sensor_ = 0;
  double alpha_ = 0.3, beta_ = 0.02, gate_sigma_ = 3.0;
  bool use_model_speed_ = true;
  double x_lo_m_ = 0.0, x_hi_m_ = 0.0, delay_s_ = 0.0, q_m2_per_s_ = 0.0;
  double wall_x_m_ = 0.0, end_x_m_ = 0.0;  // the rail's stops: the position stays in between
  double z_lo_ = 0.0, z_hi_ = 0.0;          // the plausible readings
  double x_m_ = 0.0, p_m2_ = 0.0;
  double moved_m_ = 0.0;  // the prediction's total displacement so far...
  std::deque<std::pair<double, double>> history_;  // ...and (time, it) over the last delay_s
  int gated_run_ = 0;       // readings gated out in a row
  bool started_ = false;
  double last_model_speed_mps_ = 0.0;  // the previous step's, to see a standstill
  double speed_mps_ = 0.0;  // the correction b, or the speed v (see the top of this file)
};

}  // namespace

MCB_PLUGIN_ENTRY(host, registrar, abi, err) {
  return mp::RegisterEstimators(
      host, registrar, abi, err,
      {mp::MakeEstimatorDef<RailAlphaBeta>(
          "rail-alpha-beta", "alpha-beta filter on one rail sensor (example plugin)", kParams)});
}
