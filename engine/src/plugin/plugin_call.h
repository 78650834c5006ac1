#pragma once
// Shared by the planar and rail adapters: calling into a plugin without letting a C++ exception
// cross back, and the pre-filled belief and its conversion.
#include <limits>
#include <string>
#include <vector>

#include "mcb/estimator/belief.h"
#include "mcb/plugin/host_api.h"
#include "mcbench/estimator_plugin.h"

namespace mcb::plugin_call {

inline constexpr const char* kThrew = "threw an exception across the C ABI";

// A belief as the host pre-fills it: NaN mean and covariance, diagnostics "not reported".
inline mcb_belief EmptyBelief() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  mcb_belief b{};
  for (double& m : b.mean) m = nan;
  for (double& c : b.covariance) c = nan;
  b.measurements_used = -1;
  b.measurements_rejected = -1;
  b.nis = nan;
  b.nis_dof = 0;
  b.ess = nan;
  b.particles = 0;
  b.resampled = 0;
  b.recovered = 0;
  return b;
}

// The create() arguments both robots share; the caller sets args.rail or args.planar. A stream
// wrapper without a stream (a null Rng) is passed as null.
inline mcb_create_args CreateArgs(mcb_rng* rng, mcb_rng* init_rng,
                                  const std::vector<double>& params, std::uint64_t trial) {
  mcb_create_args args{};
  args.host = &HostApi();
  args.rng = rng->rng != nullptr ? rng : nullptr;
  args.init_rng = init_rng->rng != nullptr ? init_rng : nullptr;
  args.params = params.empty() ? nullptr : params.data();
  args.param_count = static_cast<std::uint32_t>(params.size());
  args.trial = trial;
  return args;
}

inline void ToBelief(const mcb_belief& in, Belief* out) {
  for (int i = 0; i < 3; ++i) out->mean[i] = in.mean[i];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out->covariance(r, c) = in.covariance[3 * r + c];
  out->measurements_used = in.measurements_used;
  out->measurements_rejected = in.measurements_rejected;
  out->nis = in.nis;
  out->nis_dof = in.nis_dof;
  out->ess = in.ess;
  out->particles = in.particles;
  out->resampled = in.resampled != 0;
  out->recovered = in.recovered != 0;
}

// Calls step(); ok, or the message "<type>: step <k>: <why>".
inline StepStatus Step(const PluginEstimator& e, void* state, const void* step,
                       std::uint64_t index, Belief* out) {
  mcb_belief belief = EmptyBelief();
  mcb_error err{};
  mcb_status status = MCB_ERROR;
  std::string why;
  try {
    status = e.step(state, step, &belief, &err);
    if (status != MCB_OK) why = PluginErrorText(err);
  } catch (...) {
    why = kThrew;
  }
  if (!why.empty())
    return StepStatus::Error(e.type + ": step " + std::to_string(index) + ": " + why);
  ToBelief(belief, out);
  return StepStatus::Ok();
}

// Calls create(); "" or the message "<type>: create: <why>".
inline std::string Create(const PluginEstimator& e, const mcb_create_args& args, void** state) {
  mcb_error err{};
  *state = nullptr;
  try {
    if (e.create(&args, state, &err) == MCB_OK) return "";
    return e.type + ": create: " + PluginErrorText(err);
  } catch (...) {
    return e.type + ": create: " + kThrew;
  }
}

inline void Destroy(const PluginEstimator& e, void* state) {
  try {
    e.destroy(state);
  } catch (...) {
    // Nothing to report to: the trial is over. The state may leak.
  }
}

// "" or the message for a wrong number of parameter values.
inline std::string CheckParamCount(const PluginEstimator& e, std::size_t n) {
  if (n == e.params.size()) return "";
  return e.type + ": create: " + std::to_string(n) + " parameter values for its " +
         std::to_string(e.params.size()) + " parameters";
}

}  // namespace mcb::plugin_call
