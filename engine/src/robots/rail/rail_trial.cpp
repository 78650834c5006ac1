// Rail trial: source + any rail estimator, step by step. Gauss-Markov discretisation
// e_{j+1} = a e_j + sigma sqrt(1 - a^2) n, a = exp(-dt/tau) (Gelb, "Applied Optimal
// Estimation" (1974), 3.8).
#include "mcb/robots/rail/rail_trial.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "mcb/core/random.h"
#include "mcb/core/ziggurat.h"
#include "mcb/robots/rail/rail_crlb.h"
#include "mcb/robots/rail/rail_ekf_estimator.h"

namespace mcb {

RailTrialRunner::RailTrialRunner(RailTrialSetup setup) : setup_(std::move(setup)) {
  const RailLog& run = *setup_.run;
  const std::size_t n = run.size();
  if (!setup_.estimator)
    setup_.estimator = MakeRailEkfFactory(setup_.filter, setup_.models, setup_.run);
  model_speed_ = ModelledSpeeds(setup_.models->motion, run.time_s, run.command_mps);
  if (run.has_truth()) {
    rail_lo_m_ = *std::min_element(run.range_m.begin(), run.range_m.end());
    rail_hi_m_ = *std::max_element(run.range_m.begin(), run.range_m.end());
  }
  if (setup_.simulated && n > 0) {
    const RailMotionModel& m = setup_.models->motion;
    world_decay_.resize(n - 1);
    world_w_sigma_.resize(n - 1);
    world_e_sigma_.resize(n - 1);
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const double dt = run.time_s[k + 1] - run.time_s[k];
      const double a = std::exp(-dt / std::max(m.gm_tau_s, 1e-6));
      world_decay_[k] = a;
      world_w_sigma_[k] =
          m.q_white_m2_per_m > 0.0
              ? std::sqrt((m.q_white_m2_per_s + m.q_white_m2_per_m * std::abs(model_speed_[k])) * dt)
              : std::sqrt(m.q_white_m2_per_s * dt);
      world_e_sigma_[k] = DriftSigma(m) * std::sqrt(1.0 - a * a);
    }
    const std::size_t n_sensors = std::min<std::size_t>(setup_.models->sensors.size(), kRailSensorCount);
    for (std::size_t s = 0; s < n_sensors; ++s) {
      const double delay = setup_.models->sensors[s].delay_s;
      if (!(delay > 0)) continue;
      DelayedIndex& d = delayed_[s];
      d.lo.resize(n);
      d.u.resize(n);
      std::size_t j = 0;  // first index with time > t - delay (the times increase)
      for (std::size_t k = 0; k < n; ++k) {
        const double t = run.time_s[k] - delay;
        while (j < n && run.time_s[j] <= t) ++j;
        if (t <= run.time_s.front()) {
          d.lo[k] = 0;
          d.u[k] = -1.0;
        } else if (t >= run.time_s.back()) {
          d.lo[k] = n - 1;
          d.u[k] = -1.0;
        } else {
          d.lo[k] = j - 1;
          d.u[k] = (t - run.time_s[j - 1]) / (run.time_s[j] - run.time_s[j - 1]);
        }
      }
    }
  }
  if (!setup_.simulated && run.has_truth()) {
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
  // The stream's standard normals, the ziggurat's in blocks of 256 (mcb/core/ziggurat.h).
  ZigguratNormals normal(MakeStream(context.seed, context.trial, Purpose::kWorld, 0));
  double x = run.has_truth() ? run.range_m[0] : 0.1;
  // The drift model of rail_models.h: speed s + c e, c = DriftScale(m, s).
  double e = DriftSigma(m) * normal.Next();
  for (std::size_t k = 0; k < n; ++k) {
    (*truth)[k] = x;
    // At rest (modelled speed 0 over [t_k, t_k+1]) the robot holds still: no drift, no white
    // noise, the speed error kept (rail_trial.h, hold_at_rest). The normals are drawn anyway.
    const bool rest = model_speed_[k] == 0.0;
    (*velocity)[k] = rest ? 0.0 : model_speed_[k] + DriftScale(m, model_speed_[k]) * e;
    if (k + 1 == n) break;
    const double dt = run.time_s[k + 1] - run.time_s[k];
    const double a = world_decay_[k], e_sigma = world_e_sigma_[k];
    const double w = world_w_sigma_[k] * normal.Next();
    const double e_next = a * e + e_sigma * normal.Next();
    if (rest) continue;
    x = std::clamp(x + dt * (*velocity)[k] + w, rail_lo_m_, rail_hi_m_);
    e = e_next;
  }
}

void RailTrialRunner::DelayedTruth(int sensor, const std::vector<double>& truth,
                                   std::vector<double>* out) const {
  const DelayedIndex& d = delayed_[static_cast<std::size_t>(sensor)];
  const std::size_t n = truth.size();
  out->resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = d.lo[k];
    const double u = d.u[k];
    (*out)[k] = u < 0.0 ? truth[i] : truth[i] + u * (truth[i + 1] - truth[i]);
  }
}

void RailTrialRunner::SimulateReadings(const TrialContext& context, int sensor,
                                       const double* delayed, std::vector<double>* z) const {
  const RailLog& run = *setup_.run;
  const RailSensorModel& m = setup_.models->sensors[sensor];
  const std::size_t n = run.size();
  Rng g = MakeStream(context.seed, context.trial, Purpose::kWorld,
                     1 + static_cast<std::uint32_t>(sensor));
  z->resize(n);
  constexpr std::size_t kBlock = 256;
  std::array<double, kBlock> u, nz, o, sigma;
  std::array<std::uint64_t, kBlock> words;
  double last_u = 0.0, last_nz = 0.0, last_o = 0.0;
  // correlated_errors: the shared part b (rail_trial.h) from the sensor's second stream.
  const bool shared = setup_.correlated_errors && m.corr_fraction > 0.0 && m.corr_length_m > 0.0;
  // (made only when drawn: a stream per sensor and trial is not free)
  std::optional<Rng> gb;
  if (shared)
    gb.emplace(MakeStream(context.seed, context.trial, Purpose::kWorld,
                          1 + static_cast<std::uint32_t>(kRailSensorCount + sensor)));
  std::array<double, kBlock> nb;
  const double white = shared ? std::sqrt(1.0 - m.corr_fraction) : 1.0;
  double b = 0.0, prev_xd = 0.0;
  for (std::size_t k0 = 0; k0 < n; k0 += kBlock) {
    const std::size_t len = std::min(kBlock, n - k0);
    // The stream's order per block: the block's normals (the ziggurat's, FillStandardNormal),
    // then one word per step, whose low and high halves are the outlier test's uniform u and the
    // outlier's quantile o (32-bit uniforms on [0, 1)).
    FillStandardNormal(g, nz.data(), len);
    g.FillU64(words.data(), len);
    for (std::size_t i = 0; i < len; ++i) {
      u[i] = static_cast<double>(static_cast<std::uint32_t>(words[i])) * 0x1p-32;
      o[i] = static_cast<double>(static_cast<std::uint32_t>(words[i] >> 32)) * 0x1p-32;
      // At rest (modelled speed 0 since the last step) a reading repeats the last one's error
      // (rail_trial.h, hold_at_rest: sensor errors are correlated over position, not time).
      const std::size_t k = k0 + i;
      if (k > 0 && model_speed_[k - 1] == 0.0) {
        u[i] = last_u;
        nz[i] = last_nz;
        o[i] = last_o;
      }
      last_u = u[i];
      last_nz = nz[i];
      last_o = o[i];
    }
    const double* xd = delayed + k0;
    double* out = z->data() + k0;
    m.PredictColumn(xd, out, len);
    m.SigmaColumn(xd, sigma.data(), len);
    if (shared) {  // z = h + sigma (b + sqrt(1 - c) n)
      FillStandardNormal(*gb, nb.data(), len);
      for (std::size_t i = 0; i < len; ++i) {
        const std::size_t k = k0 + i;
        if (k == 0) {
          b = std::sqrt(m.corr_fraction) * nb[i];
        } else if (model_speed_[k - 1] != 0.0) {  // at rest b is held with the rest
          const double r = std::exp(-std::abs(xd[i] - prev_xd) / m.corr_length_m);
          b = r * b + std::sqrt(m.corr_fraction * (1.0 - r * r)) * nb[i];
        }
        prev_xd = xd[i];
        nz[i] = b + white * nz[i];
      }
    }
    for (std::size_t i = 0; i < len; ++i) out[i] = out[i] + sigma[i] * nz[i];
    for (std::size_t i = 0; i < len; ++i)
      if (u[i] < m.outlier_rate) out[i] = m.OutlierAt(o[i]);
  }
}

TrialOutcome RailTrialRunner::Run(const TrialContext& context, StepSink* trace) const {
  const RailLog& run = *setup_.run;
  const RailFilterConfig& cfg = setup_.filter;
  const std::size_t n = run.size();
  std::vector<double> sim_truth, sim_velocity;
  // Per sensor the estimator reads: its simulated readings, every step.
  std::array<std::vector<double>, kRailSensorCount> sim_readings, delayed_truth;
  std::array<const double*, kRailSensorCount> delayed_ptr{};
  if (setup_.simulated) {
    SimulateTruth(context, &sim_truth, &sim_velocity);
    // Each sensor's delayed truth, for its readings and the bound.
    const std::size_t n_sensors = std::min<std::size_t>(setup_.models->sensors.size(), kRailSensorCount);
    for (std::size_t s = 0; s < n_sensors; ++s) {
      delayed_ptr[s] = sim_truth.data();
      if (!delayed_[s].lo.empty()) {
        DelayedTruth(static_cast<int>(s), sim_truth, &delayed_truth[s]);
        delayed_ptr[s] = delayed_truth[s].data();
      }
    }
    for (int s = 0; s < kRailSensorCount; ++s)
      if ((setup_.readings_used & (1u << s)) != 0)
        SimulateReadings(context, s, delayed_ptr[static_cast<std::size_t>(s)],
                         &sim_readings[static_cast<std::size_t>(s)]);
  }
  const bool truth = has_truth();

  // The prior, the same for every estimator.
  Rng rng = MakeStream(context.seed, context.trial, Purpose::kFilter);
  Rng init = MakeStream(context.seed, context.trial, Purpose::kInit);
  RailScenarioInfo info;
  info.models = setup_.models.get();
  info.init_x_m = cfg.init_x_m;
  info.init_sigma_m = cfg.prior_sigma_m;
  if (cfg.init == RailFilterConfig::Init::kTruth && truth) {
    const double x0 = setup_.simulated ? sim_truth[0] : run.range_m[0];
    info.init_x_m = x0 + cfg.init_sigma_m * init.Normal();
    info.init_sigma_m = cfg.init_sigma_m;
  }
  const EstimatorStreams streams{&rng, &init, context.trial};
  MadeEstimator<RailEstimator> made = setup_.estimator(info, streams);
  if (made.estimator == nullptr)
    return ErrorOutcome(made.error.empty() ? "the estimator could not be made" : made.error);
  RailEstimator& estimator = *made.estimator;

  // The bound of a simulated world (rail_crlb.h), from the prior every estimator is given;
  // computed once per trial, outside the estimator.
  std::vector<StepBound> bound;
  if (setup_.simulated && setup_.correlated_errors)
    bound = RailCorrelatedWorldBound(run.time_s, sim_truth, *setup_.models, info.init_sigma_m,
                                     model_speed_, world_decay_, delayed_ptr);
  else if (setup_.simulated)
    bound = RailSimulatorBound(run.time_s, sim_truth, *setup_.models, info.init_sigma_m,
                               model_speed_, &world_decay_, &delayed_ptr);
  TrialMetricsBuilder metrics(setup_.lost_rule);
  metrics.Reserve(n);
  StepRecord r;
  // Odometry alone (the trace's odom_* columns): the modelled speed of the commands integrated
  // from the first reference position (the prior's mean without one).
  double odom_x = truth ? (setup_.simulated ? sim_truth[0] : run.range_m[0]) : cfg.init_x_m;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) odom_x += (run.time_s[k] - run.time_s[k - 1]) * model_speed_[k - 1];
    RailStepInput in;
    in.index = k;
    in.time_s = run.time_s[k];
    in.dt_s = k == 0 ? 0.0 : run.time_s[k] - run.time_s[k - 1];
    in.v_cmd_mps = run.command_mps[k];
    in.model_speed_mps = model_speed_[k];
    for (int s = 0; s < kRailSensorCount; ++s) {
      double& z = in.readings[static_cast<std::size_t>(s)];
      if ((setup_.readings_used & (1u << s)) == 0) {
        z = kNaN;
      } else if (setup_.simulated) {
        z = sim_readings[static_cast<std::size_t>(s)][k];
      } else {
        const std::vector<double>& readings = run.reading[static_cast<std::size_t>(s)];
        z = k < readings.size() ? readings[k] : kNaN;
      }
    }
    Belief b;
    const StepStatus status = estimator.Step(in, &b);
    if (!status.ok) return ErrorOutcome("step " + std::to_string(k) + ": " + status.message);
    const double x = b.mean[0], var_x = b.covariance(0, 0);
    if (!std::isfinite(x) || !std::isfinite(var_x) || var_x < 0.0)
      return ErrorOutcome("step " + std::to_string(k) +
                          ": the estimator returned a non-finite position or Var[x]");
    r = StepRecord{};
    r.step = k;
    r.time_s = run.time_s[k];
    CopyDiagnostics(b, &r);
    if (k < bound.size()) r.bound_position_sigma_m = bound[k].position_sigma_m;
    r.estimate = {x, b.mean[1], kNaN};
    r.sigma = {std::sqrt(var_x), std::sqrt(b.covariance(1, 1)), kNaN};
    r.odometry = {odom_x, model_speed_[k], kNaN};
    if (truth) {
      const double xt = setup_.simulated ? sim_truth[k] : run.range_m[k];
      const double vt = setup_.simulated ? sim_velocity[k] : truth_velocity_[k];
      r.has_truth = true;
      r.truth = {xt, vt, kNaN};
      const double e = x - xt;
      r.position_error_m = std::abs(e);
      r.nees = e * e / var_x;
      r.nees_dof = 1;
    }
    metrics.Add(r);
    if (trace != nullptr) trace->OnStep(r);
  }
  return metrics.Finish();
}

}  // namespace mcb
