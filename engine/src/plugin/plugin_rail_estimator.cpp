// The rail adapter (plugin/plugin_factories.h): RailScenarioInfo -> mcb_rail_scenario,
// RailStepInput -> mcb_rail_step, mcb_belief -> Belief.
#include "mcb/plugin/plugin_factories.h"
#include "plugin/plugin_call.h"

namespace mcb {
namespace {

class PluginRailEstimator : public RailEstimator {
 public:
  PluginRailEstimator(std::shared_ptr<const PluginEstimator> def, const EstimatorStreams& streams)
      : def_(std::move(def)) {
    rng_.rng = streams.filter;
    init_rng_.rng = streams.init;
  }
  ~PluginRailEstimator() override {
    if (created_) plugin_call::Destroy(*def_, state_);
  }
  PluginRailEstimator(const PluginRailEstimator&) = delete;
  PluginRailEstimator& operator=(const PluginRailEstimator&) = delete;

  // "" or the error; what create() is given lives in *this (the models in the caller's info).
  std::string Create(const RailScenarioInfo& info, const std::vector<double>& params,
                     std::uint64_t trial) {
    if (info.models == nullptr) return def_->type + ": create: the scenario has no rail models";
    const RailModels& models = *info.models;
    mcb_rail_scenario& s = scenario_;
    for (int i = 0; i < MCB_RAIL_SENSOR_COUNT; ++i) {
      const RailSensorModel& m = models.sensors[static_cast<std::size_t>(i)];
      mcb_rail_sensor_info& o = s.sensors[i];
      o.usable = (m.usable_lo_m < m.usable_hi_m && !m.params.empty()) ? 1 : 0;
      o.x_lo_m = m.usable_lo_m;
      o.x_hi_m = m.usable_hi_m;
      o.delay_s = m.delay_s;
      o.outlier_rate = m.outlier_rate;
    }
    s.models = &models;
    s.motion_gain = models.motion.gain;
    s.motion_lag_s = models.motion.lag_s;
    s.motion_q_m2_per_s = models.motion.q_m2_per_s;
    s.init_x_m = info.init_x_m;
    s.init_sigma_m = info.init_sigma_m;
    s.wall_x_m = models.motion.wall_stop_m;
    s.end_x_m = models.motion.far_stop_m;

    mcb_create_args args = plugin_call::CreateArgs(&rng_, &init_rng_, params, trial);
    args.rail = &s;
    std::string error = plugin_call::Create(*def_, args, &state_);
    created_ = error.empty();
    return error;
  }

  StepStatus Step(const RailStepInput& in, Belief* out) override {
    mcb_rail_step s{};
    s.index = in.index;
    s.time_s = in.time_s;
    s.dt_s = in.dt_s;
    s.v_cmd_mps = in.v_cmd_mps;
    s.model_speed_mps = in.model_speed_mps;
    for (int i = 0; i < MCB_RAIL_SENSOR_COUNT; ++i)
      s.readings[i] = in.readings[static_cast<std::size_t>(i)];
    return plugin_call::Step(*def_, state_, &s, in.index, out);
  }

 private:
  std::shared_ptr<const PluginEstimator> def_;
  mcb_rail_scenario scenario_{};
  mcb_rng rng_, init_rng_;
  void* state_ = nullptr;
  bool created_ = false;
};

}  // namespace

PluginRailFactory MakePluginRailFactory(std::shared_ptr<const PluginEstimator> estimator,
                                        std::vector<double> param_values) {
  MCB_ASSERT(estimator != nullptr && estimator->robot_id == MCB_ROBOT_RAIL,
             "MakePluginRailFactory needs a rail plugin estimator");
  return [estimator = std::move(estimator), params = std::move(param_values)](
             const RailScenarioInfo& info,
             const EstimatorStreams& streams) -> MadeEstimator<RailEstimator> {
    MadeEstimator<RailEstimator> made;
    made.error = plugin_call::CheckParamCount(*estimator, params.size());
    if (!made.error.empty()) return made;
    auto e = std::make_unique<PluginRailEstimator>(estimator, streams);
    made.error = e->Create(info, params, streams.trial);
    if (made.error.empty()) made.estimator = std::move(e);
    return made;
  };
}

}  // namespace mcb
