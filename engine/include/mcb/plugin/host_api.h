#pragma once
// The host's side of the plugin ABI (include/mcbench/estimator_plugin.h): the function table a
// plugin is given (random streams, rail sensor evaluation, estimator registration) and the
// definitions of the ABI's opaque types.
//
//   next_u64 / uniform / normal / fill_normal -> mcb::Rng::NextU64 / Uniform / Normal / FillNormal
//   rail_sensor_eval(models, s, x) -> RailSensorModel::Predict / JacobianX / Sigma of sensor s of
//     the RailModels `models` points to; MCB_ERROR for s outside 0..5 or an unusable sensor
//     (no usable range: usable_lo_m >= usable_hi_m, or no curve parameters).
//   register_estimator -> CopyEstimatorDefinition (plugin/estimator_definition.h) into the
//     registrar; the first bad definition is kept and fails the whole library.
//
// The table is a constant (no state); everything a call needs comes in through its arguments.
#include <optional>
#include <string>
#include <vector>

#include "mcb/core/input_error.h"
#include "mcb/core/random.h"
#include "mcb/plugin/plugin_estimator.h"
#include "mcbench/estimator_plugin.h"

// A host random stream as a plugin sees it: a view of one of the trial's mcb::Rng (not owned).
struct mcb_rng {
  mcb::Rng* rng = nullptr;
};

// One library's registration context, alive while its entry point runs.
struct mcb_registrar {
  std::string library_path;
  // The version the plugin wrote through the entry point's plugin_abi_version (it must write
  // it before registering anything; definitions of another version are not read).
  const std::uint32_t* plugin_abi_version = nullptr;
  std::vector<mcb::PluginEstimator> estimators;
  std::optional<mcb::InputError> error;  // the first bad definition
};

namespace mcb {

// The host function table (abi_version = MCB_PLUGIN_ABI_VERSION, struct_size = its size).
const mcb_host_api& HostApi();

// Copies a C string into a fixed-size mcb_error, truncating and NUL-terminating.
void SetPluginError(mcb_error* err, const std::string& message);
// The message in an mcb_error a plugin filled (read up to its capacity; "(no message)" if empty).
std::string PluginErrorText(const mcb_error& err);

}  // namespace mcb
