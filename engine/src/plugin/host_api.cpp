#include "mcb/plugin/host_api.h"

#include <algorithm>
#include <cstring>

#include "mcb/robots/rail/rail_models.h"
#include "mcb/plugin/estimator_definition.h"

namespace mcb {
namespace {

mcb_status RegisterEstimator(mcb_registrar* registrar, const mcb_estimator_def* def,
                             mcb_error* err) {
  auto refuse = [&](const std::string& message) {
    if (!registrar->error) registrar->error = InputError{registrar->library_path, message,
                                                         "bad_plugin"};
    if (err != nullptr) SetPluginError(err, message);
    return MCB_ERROR;
  };
  if (registrar->plugin_abi_version == nullptr ||
      *registrar->plugin_abi_version != MCB_PLUGIN_ABI_VERSION)
    return refuse("register_estimator called before the plugin set its ABI version to " +
                  std::to_string(MCB_PLUGIN_ABI_VERSION));
  if (def == nullptr) return refuse("register_estimator called with a null definition");
  auto copied = CopyEstimatorDefinition(*def, registrar->library_path);
  if (!copied) {
    if (!registrar->error) registrar->error = copied.error();
    if (err != nullptr) SetPluginError(err, copied.error().message);
    return MCB_ERROR;
  }
  for (const auto& e : registrar->estimators)
    if (e.robot == copied->robot && e.type == copied->type)
      return refuse("estimator '" + e.type + "' (" + e.robot +
                    ") is registered twice; a type must be unique per robot");
  registrar->estimators.push_back(std::move(copied.value()));
  return MCB_OK;
}

std::uint64_t NextU64(mcb_rng* rng) { return rng->rng->NextU64(); }
double Uniform(mcb_rng* rng) { return rng->rng->Uniform(); }
double Normal(mcb_rng* rng) { return rng->rng->Normal(); }
void FillNormal(mcb_rng* rng, double* out, std::size_t n) { rng->rng->FillNormal(out, n); }

mcb_status RailSensorEval(const void* models, std::int32_t sensor, double x_m, double* h,
                          double* dh_dx, double* sigma) {
  if (models == nullptr || sensor < 0 || sensor >= kRailSensorCount) return MCB_ERROR;
  const RailSensorModel& m = static_cast<const RailModels*>(models)->sensors[sensor];
  if (!(m.usable_lo_m < m.usable_hi_m) || m.params.empty()) return MCB_ERROR;
  if (h != nullptr) *h = m.Predict(x_m);
  if (dh_dx != nullptr) *dh_dx = m.JacobianX(x_m);
  if (sigma != nullptr) *sigma = m.Sigma(x_m);
  return MCB_OK;
}

}  // namespace

const mcb_host_api& HostApi() {
  static const mcb_host_api kApi{MCB_PLUGIN_ABI_VERSION,
                                 static_cast<std::uint32_t>(sizeof(mcb_host_api)),
                                 &RegisterEstimator,
                                 &NextU64,
                                 &Uniform,
                                 &Normal,
                                 &FillNormal,
                                 &RailSensorEval};
  return kApi;
}

void SetPluginError(mcb_error* err, const std::string& message) {
  const std::size_t n = std::min(message.size(), std::size_t{MCB_ERROR_CAPACITY - 1});
  std::memcpy(err->message, message.data(), n);
  err->message[n] = '\0';
}

std::string PluginErrorText(const mcb_error& err) {
  const char* end = std::find(err.message, err.message + MCB_ERROR_CAPACITY, '\0');
  const auto n = static_cast<std::size_t>(end - err.message);
  if (n == 0) return "(no message)";
  return std::string(err.message, n);
}

}  // namespace mcb
