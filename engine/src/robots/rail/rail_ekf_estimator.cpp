// The rail EKF behind the rail estimator interface.
#include "mcb/robots/rail/rail_ekf_estimator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "mcb/robots/rail/calib/delay.h"
#include "mcb/robots/rail/calib/error_correlation.h"
#include "mcb/robots/rail/rail_ekf.h"
#include "mcb/robots/rail/rail_error_states.h"
#include "robots/rail/rail_error_states_n.h"

namespace mcb {

namespace {

std::vector<double> Cumulative(const std::vector<double>& time_s, const std::vector<double>& s) {
  std::vector<double> d(time_s.size(), 0.0);
  for (std::size_t k = 1; k < time_s.size(); ++k)
    d[k] = d[k - 1] + s[k - 1] * (time_s[k] - time_s[k - 1]);
  return d;
}

// Everything that depends on the profile but not on the trial.
struct RailEkfPlan {
  RailFilterConfig config;
  std::shared_ptr<const RailModels> models;
  std::vector<double> speed;                 // s_k of the filter's motion model
  std::vector<std::vector<double>> offset;   // per selected sensor: D_k - D(t_k - delay)
  // Per step k >= 1 (velocity state): dt_k = t_k - t_{k-1} and the drift's decay
  // exp(-dt_k / tau) over it, once for every trial (the profile's steps differ in their last bits,
  // so a per-trial cache of the last dt's decay would miss nearly every step).
  std::vector<double> dt, decay;
};

std::shared_ptr<const RailEkfPlan> MakePlan(const RailFilterConfig& config,
                                            std::shared_ptr<const RailModels> models,
                                            const RailLog& run) {
  auto plan = std::make_shared<RailEkfPlan>();
  plan->config = config;
  plan->models = std::move(models);
  const std::size_t n = run.size();
  plan->speed = ModelledSpeeds(config.motion, run.time_s, run.command_mps);
  const std::vector<double> disp = Cumulative(run.time_s, plan->speed);
  for (RailSensor s : config.sensors) {
    const double delay =
        config.compensate_delay ? plan->models->sensors[static_cast<int>(s)].delay_s : 0.0;
    std::vector<double> off(n, 0.0);
    if (delay > 0)
      for (std::size_t k = 0; k < n; ++k)
        off[k] = disp[k] - InterpolateAt(run.time_s, disp, run.time_s[k] - delay);
    plan->offset.push_back(std::move(off));
  }
  if (config.velocity_state) {
    const double tau = std::max(config.motion.gm_tau_s, 1e-3);  // as noise_.tau_s below
    plan->dt.assign(n, 0.0);
    plan->decay.assign(n, 1.0);
    for (std::size_t k = 1; k < n; ++k) {
      plan->dt[k] = run.time_s[k] - run.time_s[k - 1];
      plan->decay[k] = std::exp(-plan->dt[k] / tau);
    }
  }
  return plan;
}

class RailEkfEstimator final : public RailEstimator {
 public:
  RailEkfEstimator(std::shared_ptr<const RailEkfPlan> plan, const RailScenarioInfo& info)
      : plan_(std::move(plan)) {
    const RailFilterConfig& cfg = plan_->config;
    b_.x_m = info.init_x_m;
    b_.P_m2 = info.init_sigma_m * info.init_sigma_m;
    noise_.velocity_state = cfg.velocity_state;
    if (cfg.velocity_state) {
      noise_.q_m2_per_s = cfg.motion.q_white_m2_per_s;
      noise_.q_m2_per_m = cfg.motion.q_white_m2_per_m;
      noise_.proportional = cfg.motion.gm_sigma_rel > 0.0;
      noise_.tau_s = std::max(cfg.motion.gm_tau_s, 1e-3);
      noise_.sigma_e_mps = DriftSigma(cfg.motion);
      b_.P11 = noise_.sigma_e_mps * noise_.sigma_e_mps;
    } else {
      noise_.q_m2_per_s = cfg.motion.q_m2_per_s;
    }
    noise_.x_min_m = cfg.motion.wall_stop_m;
    noise_.x_max_m = cfg.motion.far_stop_m;
    for (std::size_t i = 0; i < cfg.sensors.size(); ++i) {
      models_.push_back(&plan_->models->sensors[static_cast<int>(cfg.sensors[i])]);
      plausible_.push_back(models_.back()->PlausibleSpan());
      state_of_[i] = -1;
      const RailSensorModel& m = *models_.back();
      if (cfg.sensor_error_state && m.corr_fraction > 0.0 && m.corr_length_m > 0.0) {
        state_of_[i] = error_states_;
        corr_c_[static_cast<std::size_t>(error_states_)] = m.corr_fraction;
        corr_L_[static_cast<std::size_t>(error_states_)] = m.corr_length_m;
        ++error_states_;
      }
    }
    if (error_states_ > 0) ab_ = AugmentRailBelief(b_, corr_c_.data(), error_states_);
  }

  // The default sizes (one or two error states: a state of 3 or 4) take a path written out for
  // that size (rail_error_states_n.h, inline and unrolled), compiled for baseline x86-64 and for
  // AVX2 (a row of four entries per operation; core/simd_dispatch.h, the same bits: IEEE
  // operations only, no FMA; the AVX-512 level runs the AVX2 variant). Other sizes, and the
  // filter without error states, run the generic body.
  StepStatus Step(const RailStepInput& in, Belief* out) override {
    switch (error_states_) {
      case 1: return simd::Dispatch(&StepBaseline<3>, &StepAvx2<3>, &StepAvx2<3>, this, in, out);
      case 2: return simd::Dispatch(&StepBaseline<4>, &StepAvx2<4>, &StepAvx2<4>, this, in, out);
      default: return StepBody<0>(in, out);
    }
  }

 private:
  template <int kN>
  static StepStatus StepBaseline(RailEkfEstimator* self, const RailStepInput& in, Belief* out) {
    return self->StepBody<kN>(in, out);
  }
  template <int kN>
  MCB_TARGET_AVX2 static StepStatus StepAvx2(RailEkfEstimator* self, const RailStepInput& in,
                                             Belief* out) {
    return self->StepBody<kN>(in, out);
  }

  // One step; kN > 0: the error states' size is kN (error_states_ == kN - 2), 0: any.
  template <int kN>
  MCB_KERNEL_INLINE StepStatus StepBody(const RailStepInput& in, Belief* out) {
    const RailFilterConfig& cfg = plan_->config;
    const std::size_t k = in.index;
    if (k >= plan_->speed.size())
      return StepStatus::Error("the rail EKF was given step " + std::to_string(k) +
                               " of a profile with " + std::to_string(plan_->speed.size()));
    // At rest (rail_trial.h, hold_at_rest) the belief is held: no motion, no new information.
    const bool hold = cfg.hold_at_rest && k > 0 && plan_->speed[k - 1] == 0.0;
    if (k > 0 && !hold) {
      // The plan's decay where the step is the profile's (always, from RailTrialRunner).
      const double a = !noise_.velocity_state       ? 1.0
                       : in.dt_s == plan_->dt[k]    ? plan_->decay[k]
                                                    : std::exp(-in.dt_s / noise_.tau_s);
      if (error_states_ > 0) {
        // Each error state decays with the step's modelled travel (rail_error_states.h).
        std::array<double, kRailSensorCount> r;
        const double d = std::abs((plan_->speed[k - 1] + (noise_.proportional ? plan_->speed[k - 1] : (cfg.velocity_state ? 1.0 : 0.0)) * ab_.mean[1]) * in.dt_s);
        for (int j = 0; j < error_states_; ++j) {  // sensors often share L (calibrate's grid)
          const std::size_t u = static_cast<std::size_t>(j);
          r[u] = j > 0 && corr_L_[u] == corr_L_[u - 1] ? r[u - 1] : std::exp(-d / corr_L_[u]);
        }
        if constexpr (kN > 0)
          RailPredictErrorStatesN<kN>(&ab_, plan_->speed[k - 1], in.dt_s, a, noise_, r.data(),
                                      corr_c_.data());
        else
          RailPredictErrorStates(&ab_, plan_->speed[k - 1], in.dt_s, a, noise_, r.data(),
                                 corr_c_.data());
        b_ = RailBeliefOf(ab_);
      } else {
        RailPredictDecayed(&b_, plan_->speed[k - 1], in.dt_s, a, noise_);
      }
      const double du = in.v_cmd_mps - prev_v_cmd_mps_;
      if (du != 0.0) {  // the response to a command step is uncertain
        const double v = cfg.motion.step_sigma_per_mps * du;
        // ~0.5 s of it on the position; on e where e is in m/s.
        if (cfg.velocity_state && !noise_.proportional) b_.P11 += v * v; else b_.P_m2 += v * v * 0.25;
        if (error_states_ > 0) {
          ab_.P[0][0] = b_.P_m2;
          ab_.P[1][1] = b_.P11;
        }
      }
    }
    prev_v_cmd_mps_ = in.v_cmd_mps;
    const std::size_t n_sensors = cfg.sensors.size();
    int used = 0, rejected = 0, nis_dof = 0;
    double nis_sum = 0.0;
    BlueAccumulator blue;
    for (std::size_t i = 0; i < n_sensors; ++i) {
      const RailSensorModel& m = *models_[i];
      const double z = in.readings[static_cast<std::size_t>(cfg.sensors[i])];
      const double offset = plan_->offset[i][k];
      if (hold) continue;
      if (cfg.fusion == RailFusion::kBlue) {
        switch (blue.Add(b_, m, z, offset, cfg.gate_chi2)) {
          case UpdateResult::kAccepted:  // provisionally; see Apply below
            break;
          case UpdateResult::kRejected:
            ++gated_run_[i];
            break;
          case UpdateResult::kImplausible:
            ++rejected;
            break;
          case UpdateResult::kOutOfRange:
            break;
        }
        continue;
      }
      double nis = 0.0;
      if (error_states_ > 0) {
        const int j = state_of_[i];
        const double c = j >= 0 ? corr_c_[static_cast<std::size_t>(j)] : 0.0;
        const UpdateResult res =
            kN > 0 ? RailUpdateErrorStateN<(kN > 0 ? kN : 2)>(&ab_, m, plausible_[i], z, offset,
                                                               cfg.gate_chi2, j, c, &nis)
                   : RailUpdateErrorState(&ab_, m, plausible_[i], z, offset, cfg.gate_chi2, j, c,
                                          &nis);
        if (res == UpdateResult::kAccepted) {
          ++used;
          gated_run_[i] = 0;
          nis_sum += nis;
          ++nis_dof;
        } else if (res == UpdateResult::kRejected) {
          ++rejected;
          ++gated_run_[i];
        } else if (res == UpdateResult::kImplausible) {
          ++rejected;
        }
        continue;
      }
      const double scale = cfg.sensor_correlation && std::isfinite(last_used_x_[i])
                               ? CorrelatedReadingVarianceScale(m.corr_fraction, m.corr_length_m,
                                                                b_.x_m - last_used_x_[i])
                               : 1.0;
      switch (RailUpdate(&b_, m, plausible_[i], z, offset, cfg.gate_chi2, &nis, scale)) {
        case UpdateResult::kAccepted:
          last_used_x_[i] = b_.x_m;
          ++used;
          gated_run_[i] = 0;
          nis_sum += nis;
          ++nis_dof;
          break;
        case UpdateResult::kRejected:
          ++rejected;
          ++gated_run_[i];
          break;
        case UpdateResult::kImplausible:  // counted, but not a sign of lock-out
          ++rejected;
          break;
        case UpdateResult::kOutOfRange:
          break;
      }
    }
    if (cfg.fusion == RailFusion::kBlue) {
      double nis = 0.0;
      rejected += blue.rejected;
      const bool applied = blue.Apply(&b_, cfg.gate_chi2, &nis);
      if (applied) {
        used = blue.used;
        nis_sum = nis;
        nis_dof = 1;
      } else {
        rejected += blue.used;
      }
      for (std::size_t i = 0; i < n_sensors; ++i)
        if (blue.accepted_mask & (1u << i)) gated_run_[i] = applied ? 0 : gated_run_[i] + 1;
    }
    // Lock-out recovery: a sensor whose in-range, plausible readings were all gated out for
    // lockout_steps steps in a row means the belief is too confident (with a 20% outlier rate
    // that happens by chance about once per run, and costs one mild widening).
    bool locked_out = false;
    for (std::size_t i = 0; i < n_sensors && !hold; ++i)
      locked_out |= gated_run_[i] >= cfg.lockout_steps;
    // Not beyond the rail's length squared: a belief that wide is anywhere on the rail already,
    // and doubling on would overflow (a filter that lost the robot for thousands of steps).
    const double rail_m = noise_.x_max_m - noise_.x_min_m;
    if (error_states_ > 0) {
      b_ = RailBeliefOf(ab_);
      if (locked_out && b_.P_m2 < rail_m * rail_m) {
        // D P D with D = diag(sqrt f, sqrt f, 1, ..): [x, e] scaled by f as below, the error
        // states kept, the whole still positive semi-definite.
        const double f = cfg.lockout_inflation, sf = std::sqrt(f);
        for (int i = 0; i < ab_.size; ++i)
          for (int j = 0; j < ab_.size; ++j)
            ab_.P[i][j] *= (i < 2 ? sf : 1.0) * (j < 2 ? sf : 1.0);
        b_ = RailBeliefOf(ab_);
      }
    } else if (locked_out && b_.P_m2 < rail_m * rail_m) {
      b_.P_m2 *= cfg.lockout_inflation;
      b_.P01 *= cfg.lockout_inflation;
      b_.P11 *= cfg.lockout_inflation;
    }
    const double c = noise_.proportional ? plan_->speed[k] : 1.0;  // speed error = c e
    out->mean = {b_.x_m, plan_->speed[k] + c * b_.e_mps, 0.0};
    out->covariance.setZero();
    out->covariance(0, 0) = b_.P_m2;
    out->covariance(0, 1) = out->covariance(1, 0) = c * b_.P01;
    out->covariance(1, 1) = cfg.velocity_state ? c * c * b_.P11 : kNaN;
    out->measurements_used = used;
    out->measurements_rejected = rejected;
    if (nis_dof > 0) {
      out->nis = nis_sum;
      out->nis_dof = nis_dof;
    }
    return StepStatus::Ok();
  }

  std::shared_ptr<const RailEkfPlan> plan_;
  std::vector<const RailSensorModel*> models_;  // per selected sensor
  std::vector<RailReadingSpan> plausible_;       // per selected sensor: its PlausibleSpan()
  RailBelief b_;
  RailProcessNoise noise_;
  double prev_v_cmd_mps_ = 0.0;
  std::array<int, kRailSensorCount> gated_run_{};
  // sensor_error_state: per selected sensor its error state (-1: none), and per state c and L.
  std::array<int, kRailSensorCount> state_of_{};
  std::array<double, kRailSensorCount> corr_c_{}, corr_L_{};
  int error_states_ = 0;
  RailErrorStateBelief ab_;  // [x, e, b..] when error_states_ > 0 (b_ its [x, e] block)
  // The estimate at each sensor's last used reading (sensor_correlation); NaN before the first.
  std::array<double, kRailSensorCount> last_used_x_ = [] {
    std::array<double, kRailSensorCount> a{};
    a.fill(std::numeric_limits<double>::quiet_NaN());
    return a;
  }();  // consecutive gated-out readings per sensor
};

}  // namespace

RailEstimatorFactory MakeRailEkfFactory(const RailFilterConfig& config,
                                        std::shared_ptr<const RailModels> models,
                                        std::shared_ptr<const RailLog> profile) {
  std::shared_ptr<const RailEkfPlan> plan = MakePlan(config, std::move(models), *profile);
  return [plan](const RailScenarioInfo& info,
                const EstimatorStreams&) -> MadeEstimator<RailEstimator> {
    return {std::make_unique<RailEkfEstimator>(plan, info), ""};
  };
}

}  // namespace mcb
