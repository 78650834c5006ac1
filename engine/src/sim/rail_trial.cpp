// Rail trial: source + EKF, step by step. Gauss-Markov discretisation e_{j+1} = a e_j +
// sigma sqrt(1 - a^2) n, a = exp(-dt/tau) (Gelb, "Applied Optimal Estimation" (1974), 3.8).
#include "mcb/sim/rail_trial.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "mcb/calib/delay.h"
#include "mcb/core/random.h"
#include "mcb/filters/rail_ekf.h"

namespace mcb {
namespace {

std::vector<double> Cumulative(const std::vector<double>& time_s, const std::vector<double>& s) {
  std::vector<double> d(time_s.size(), 0.0);
  for (std::size_t k = 1; k < time_s.size(); ++k)
    d[k] = d[k - 1] + s[k - 1] * (time_s[k] - time_s[k - 1]);
  return d;
}

}  // namespace

RailTrialRunner::RailTrialRunner(RailTrialSetup setup) : setup_(std::move(setup)) {
  const RailLog& run = *setup_.run;
  const std::size_t n = run.size();
  filter_speed_ = ModelledSpeeds(setup_.filter.motion, run.time_s, run.command_mps);
  filter_disp_ = Cumulative(run.time_s, filter_speed_);
  for (RailSensor s : setup_.filter.sensors) {
    const double delay =
        setup_.filter.compensate_delay ? setup_.models->sensors[static_cast<int>(s)].delay_s : 0.0;
    std::vector<double> off(n, 0.0);
    if (delay > 0)
      for (std::size_t k = 0; k < n; ++k)
        off[k] = filter_disp_[k] - InterpolateAt(run.time_s, filter_disp_, run.time_s[k] - delay);
    offset_.push_back(std::move(off));
  }
  if (setup_.simulated) {
    world_speed_ = ModelledSpeeds(setup_.models->motion, run.time_s, run.command_mps);
    if (run.has_truth()) {
      rail_lo_m_ = *std::min_element(run.range_m.begin(), run.range_m.end());
      rail_hi_m_ = *std::max_element(run.range_m.begin(), run.range_m.end());
    }
  } else if (run.has_truth()) {
    truth_velocity_.assign(n, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t a = k == 0 ? 0 : k - 1, b = std::min(n - 1, k + 1);
      truth_velocity_[k] = (run.range_m[b] - run.range_m[a]) / (run.time_s[b] - run.time_s[a]);
    }
  }
}

void RailTrialRunner::SimulateTruth(const TrialContext& context, std::vector<double>* truth,
                                    std::vector<double>* velocity) const {
  const RailLog& run = *setup_.run;
  const RailMotionModel& m = setup_.models->motion;
  const std::size_t n = run.size();
  truth->resize(n);
  velocity->resize(n);
  Rng rng = MakeStream(context.seed, context.trial, Purpose::kWorld, 0);
  double x = run.has_truth() ? run.range_m[0] : 0.1;
  double e = m.gm_sigma_mps * rng.Normal();
  for (std::size_t k = 0; k < n; ++k) {
    (*truth)[k] = x;
    (*velocity)[k] = world_speed_[k] + e;
    if (k + 1 == n) break;
    const double dt = run.time_s[k + 1] - run.time_s[k];
    const double w = std::sqrt(m.q_white_m2_per_s * dt) * rng.Normal();
    x = std::clamp(x + dt * (world_speed_[k] + e) + w, rail_lo_m_, rail_hi_m_);
    const double a = std::exp(-dt / std::max(m.gm_tau_s, 1e-6));
    e = a * e + m.gm_sigma_mps * std::sqrt(1.0 - a * a) * rng.Normal();
  }
}

TrialOutcome RailTrialRunner::Run(const TrialContext& context, StepSink* trace) const {
  const RailLog& run = *setup_.run;
  const RailFilterConfig& cfg = setup_.filter;
  const std::size_t n = run.size();
  const std::size_t n_sensors = cfg.sensors.size();
  std::vector<double> sim_truth, sim_velocity;
  // Per selected sensor: its model and (simulated) stream.
  std::vector<const RailSensorModel*> models(n_sensors);
  std::vector<Rng> sensor_rng;
  sensor_rng.reserve(n_sensors);
  for (std::size_t i = 0; i < n_sensors; ++i) {
    const int s = static_cast<int>(cfg.sensors[i]);
    models[i] = &setup_.models->sensors[s];
    sensor_rng.push_back(MakeStream(context.seed, context.trial, Purpose::kWorld,
                                    1 + static_cast<std::uint32_t>(s)));
  }
  if (setup_.simulated) SimulateTruth(context, &sim_truth, &sim_velocity);
  const bool truth = has_truth();

  TrialMetricsBuilder metrics(setup_.lost_rule);
  RailBelief b;
  b.x_m = cfg.init_x_m;
  b.P_m2 = cfg.prior_sigma_m * cfg.prior_sigma_m;
  if (cfg.init == RailFilterConfig::Init::kTruth && truth) {
    Rng init = MakeStream(context.seed, context.trial, Purpose::kInit);
    const double x0 = setup_.simulated ? sim_truth[0] : run.range_m[0];
    b.x_m = x0 + cfg.init_sigma_m * init.Normal();
    b.P_m2 = cfg.init_sigma_m * cfg.init_sigma_m;
  }
  RailProcessNoise noise;
  noise.velocity_state = cfg.velocity_state;
  if (cfg.velocity_state) {
    noise.q_m2_per_s = cfg.motion.q_white_m2_per_s;
    noise.tau_s = std::max(cfg.motion.gm_tau_s, 1e-3);
    noise.sigma_e_mps = cfg.motion.gm_sigma_mps;
    b.P11 = noise.sigma_e_mps * noise.sigma_e_mps;
  } else {
    noise.q_m2_per_s = cfg.motion.q_m2_per_s;
  }
  noise.x_min_m = cfg.motion.wall_stop_m;
  noise.x_max_m = cfg.motion.far_stop_m;
  std::array<int, kRailSensorCount> gated_run{};  // consecutive gated-out readings per sensor
  StepRecord r;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) {
      const double dt = run.time_s[k] - run.time_s[k - 1];
      RailPredict(&b, filter_speed_[k - 1], dt, noise);
      const double du = run.command_mps[k] - run.command_mps[k - 1];
      if (du != 0.0) {  // the response to a command step is uncertain
        const double v = cfg.motion.step_sigma_per_mps * du;
        if (cfg.velocity_state) b.P11 += v * v; else b.P_m2 += v * v * 0.25;  // ~0.5 s of it
      }
    }
    r = StepRecord{};
    r.step = k;
    r.time_s = run.time_s[k];
    r.nis = 0.0;
    BlueAccumulator blue;
    for (std::size_t i = 0; i < n_sensors; ++i) {
      const RailSensorModel& m = *models[i];
      double z;
      if (setup_.simulated) {
        Rng& g = sensor_rng[i];
        const double xd = m.delay_s > 0
                              ? InterpolateAt(run.time_s, sim_truth, run.time_s[k] - m.delay_s)
                              : sim_truth[k];
        const double u = g.Uniform(), nz = g.Normal(), o = g.Uniform();
        z = u < m.outlier_rate ? m.OutlierAt(o) : m.Predict(xd) + m.Sigma(xd) * nz;
      } else {
        z = run.of(cfg.sensors[i])[k];
      }
      if (cfg.fusion == RailFusion::kBlue) {
        switch (blue.Add(b, m, z, offset_[i][k], cfg.gate_chi2)) {
          case UpdateResult::kAccepted:  // provisionally; see Apply below
            break;
          case UpdateResult::kRejected:
            ++gated_run[i];
            break;
          case UpdateResult::kImplausible:
            ++r.measurements_rejected;
            break;
          case UpdateResult::kOutOfRange:
            break;
        }
        continue;
      }
      double nis = 0.0;
      switch (RailUpdate(&b, m, z, offset_[i][k], cfg.gate_chi2, &nis)) {
        case UpdateResult::kAccepted:
          ++r.measurements_used;
          gated_run[i] = 0;
          r.nis += nis;
          ++r.nis_dof;
          break;
        case UpdateResult::kRejected:
          ++r.measurements_rejected;
          ++gated_run[i];
          break;
        case UpdateResult::kImplausible:  // counted, but not a sign of lock-out
          ++r.measurements_rejected;
          break;
        case UpdateResult::kOutOfRange:
          break;
      }
    }
    if (cfg.fusion == RailFusion::kBlue) {
      double nis = 0.0;
      r.measurements_rejected += blue.rejected;
      const bool applied = blue.Apply(&b, cfg.gate_chi2, &nis);
      if (applied) {
        r.measurements_used = blue.used;
        r.nis = nis;
        r.nis_dof = 1;
      } else {
        r.measurements_rejected += blue.used;
      }
      for (std::size_t i = 0; i < n_sensors; ++i)
        if (blue.accepted_mask & (1u << i)) gated_run[i] = applied ? 0 : gated_run[i] + 1;
    }
    // Lock-out recovery: a sensor whose in-range, plausible readings were all gated out for
    // lockout_steps steps in a row means the belief is too confident (with a 20% outlier rate
    // that happens by chance about once per run, and costs one mild widening).
    bool locked_out = false;
    for (std::size_t i = 0; i < n_sensors; ++i) locked_out |= gated_run[i] >= cfg.lockout_steps;
    if (locked_out) {
      b.P_m2 *= cfg.lockout_inflation;
      b.P01 *= cfg.lockout_inflation;
      b.P11 *= cfg.lockout_inflation;
    }
    if (r.nis_dof == 0) r.nis = kNaN;
    r.estimate = {b.x_m, filter_speed_[k] + b.e_mps, kNaN};
    r.sigma = {std::sqrt(b.P_m2), cfg.velocity_state ? std::sqrt(b.P11) : kNaN, kNaN};
    if (truth) {
      const double xt = setup_.simulated ? sim_truth[k] : run.range_m[k];
      const double vt = setup_.simulated ? sim_velocity[k] : truth_velocity_[k];
      r.has_truth = true;
      r.truth = {xt, vt, kNaN};
      const double e = b.x_m - xt;
      r.position_error_m = std::abs(e);
      r.nees = e * e / b.P_m2;
      r.nees_dof = 1;
    }
    metrics.Add(r);
    if (trace != nullptr) trace->OnStep(r);
  }
  return metrics.Finish();
}

}  // namespace mcb
