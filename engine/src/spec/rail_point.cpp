// The rail robot's sweep point: scenario + filter JSON -> a RailTrialRunner (sim/rail_trial.h).
//
// Scenario (at /scenario), e.g. {"robot": "rail", "source": {"type": "recorded",
// "run": "enmt482/rail/training1.csv"}}. Fields of "source" (paths relative to the data root):
//   type             "recorded" | "simulated"                                    (required)
//   run              recorded: the run to filter (any rail CSV; no `range` = no truth)
//   profile          simulated: the run whose command profile is replayed through the fitted
//                    motion model; truth is the simulated position
//   rows             [first, last): only these rows of run/profile               (all)
//   calibration      sensor-model fit run        (default "enmt482/rail/calibration.csv")
//   motion_training  motion-model fit run, also used to detect sensor delays
//                                                (default "enmt482/rail/training1.csv")
//   motion_rows      [first, last): rows of motion_training used for the fit     (all)
//   models           a models file written by `mcbench calibrate -o` (instead of fitting;
//                    then outlier_rule/fit below do not apply)
//
// Filter (at /filter), e.g. {"type": "ekf", "sensors": ["sonar1", "ir3", "ir4"]}:
//   type             "ekf"                                                        (required)
//   sensors          any of sonar1 sonar2 ir1 ir2 ir3 ir4; [] = dead reckoning
//                                                      (default ["sonar1", "ir3", "ir4"])
//   state            "position_velocity": [x, e], e the speed error as a Gauss-Markov process
//                    fitted to the training run's drift (default) | "position": x only, with a
//                    random-walk q fitted at process_noise_horizon_s
//   fusion           "sequential": one EKF update per sensor in turn (default) |
//                    "blue": the report's BLUE of inverted readings, then one 1-D update
//   outlier_rule     calibration outlier rule: "irls" (L1 -> Huber -> Tukey IRLS, default) |
//                    "modified_z" (the report's Iglewicz-Hoaglin score, |M| > 3.5)
//   fit              curve fit: "lm" (Levenberg-Marquardt, default) |
//                    "gradient_descent" (the report's)
//   motion_model     "fitted": gain * u(t - lag), both fitted (default) |
//                    "report": (0.77 +/- 0.005 t) u (report Eq. 3) | "command": speed = u
//   gate_probability chi-square(1) gate on the innovation, 0.5..0.999999       (0.99 -> 6.63)
//   process_noise    m^2/s, overrides the fitted q (state "position") or the white part q_w
//                    (state "position_velocity")                              (fitted)
//   process_noise_scale   multiplies every process noise variance              (1)
//   process_noise_horizon_s  drift horizon q is fitted at, s                  (0.5)
//   sigma_scale      multiplies every sensor's fitted sigma(x)                 (1)
//   max_equiv_sigma_m  usable range: sigma(x)/|h'(x)| at most this, m         (0.25)
//   compensate_delay evaluate delayed sensors at x(t - delay)                   (true)
//   lockout_steps    steps with every in-range reading gated out before P is inflated (5)
//   lockout_inflation  factor on P per further locked-out step                  (2)
//   init             "truth": start at the first true position + N(0, init_sigma_m^2), drawn
//                    from the trial's kInit stream (default; init_sigma_m 0.01) |
//                    "prior": start at init_x_m with init_sigma_m (1.5, 2.0); runs without
//                    truth (test.csv) always use the prior
//   init_x_m, init_sigma_m  see init
// Lost rule: a trial is lost when the mean position error over its last 20 steps exceeds
// 0.1 m; converged_step uses 0.05 m. NEES is on position only (dof 1).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mcb/calib/rail_calibration.h"
#include "mcb/io/rail_log.h"
#include "mcb/io/rail_models_json.h"
#include "mcb/sim/rail_trial.h"
#include "mcb/stats/chi_square.h"
#include "spec/field_reader.h"
#include "spec/point_builder.h"

namespace mcb {
namespace {

constexpr const char* kDefaultCalibration = "enmt482/rail/calibration.csv";
constexpr const char* kDefaultMotion = "enmt482/rail/training1.csv";

struct FileRef {
  std::string path;           // as written
  std::string where;          // JSON pointer
  std::vector<double> rows;   // [first, last) or empty
};

struct RailSpec {
  bool simulated = false;
  FileRef run, calibration{kDefaultCalibration, "/scenario/source/calibration", {}},
      motion{kDefaultMotion, "/scenario/source/motion_training", {}}, models;
  RailCalibrationOptions calib;
  RailMotionKind motion_kind = RailMotionKind::kFitted;
  RailFilterConfig filter;
  double gate_probability = 0.99;
  double process_noise = -1.0, process_noise_scale = 1.0, sigma_scale = 1.0;
};

std::optional<InputError> ReadScenario(const nlohmann::json& j, RailSpec* spec) {
  FieldReader r(j, "/scenario");
  std::string robot;
  r.String("robot", &robot, true);
  if (!r.failed() && robot != "rail") r.Fail("robot", "expected \"rail\", got \"" + robot + "\"");
  r.Object("source", [&](FieldReader& s) {
    s.Enum("type", &spec->simulated, {{"recorded", false}, {"simulated", true}}, true);
    const char* key = spec->simulated ? "profile" : "run";
    s.String(key, &spec->run.path, true);
    spec->run.where = s.PointerOf(key);
    s.DoubleList("rows", &spec->run.rows, 2, 0, 1e9);
    if (s.Has("models")) {
      s.String("models", &spec->models.path);
      spec->models.where = s.PointerOf("models");
      if (s.Has("calibration")) s.Fail("calibration", "give either \"models\" or \"calibration\"");
    }
    s.String("calibration", &spec->calibration.path);
    s.String("motion_training", &spec->motion.path);
    s.DoubleList("motion_rows", &spec->motion.rows, 2, 0, 1e9);
    for (const auto* rows : {&spec->run.rows, &spec->motion.rows})
      if (rows->size() == 2 && !((*rows)[0] + 2 <= (*rows)[1]))
        s.Fail(rows == &spec->run.rows ? "rows" : "motion_rows",
               "expected [first, last) with first + 2 <= last");
  }, true);
  return r.Finish();
}

std::optional<InputError> ReadFilter(const nlohmann::json& j, RailSpec* spec) {
  FieldReader r(j, "/filter");
  std::string type;
  r.String("type", &type, true);
  if (!r.failed() && type != "ekf")
    r.Fail("type", "the rail robot has the filter \"ekf\", got \"" + type + "\"");
  if (r.Has("sensors")) {
    std::vector<std::string> names;
    r.StringList("sensors", &names);
    spec->filter.sensors.clear();
    std::vector<std::string> all;
    for (int i = 0; i < kRailSensorCount; ++i)
      all.emplace_back(RailSensorName(static_cast<RailSensor>(i)));
    for (std::size_t i = 0; i < names.size() && !r.failed(); ++i) {
      RailSensor s;
      if (!RailSensorFromName(names[i], &s)) {
        std::string msg = "unknown sensor \"" + names[i] +
                          "\"; expected sonar1, sonar2, ir1, ir2, ir3 or ir4";
        if (auto near = ClosestMatch(names[i], all); !near.empty())
          msg += " (did you mean \"" + near + "\"?)";
        r.FailAt("sensors", i, msg);
      } else if (std::find(spec->filter.sensors.begin(), spec->filter.sensors.end(), s) !=
                 spec->filter.sensors.end()) {
        r.FailAt("sensors", i, "sensor \"" + names[i] + "\" is listed twice");
      } else {
        spec->filter.sensors.push_back(s);
      }
    }
  }
  r.Enum("state", &spec->filter.velocity_state,
         {{"position_velocity", true}, {"position", false}});
  r.Enum("fusion", &spec->filter.fusion,
         {{"sequential", RailFusion::kSequential}, {"blue", RailFusion::kBlue}});
  r.Enum("outlier_rule", &spec->calib.fit.rule,
         {{"irls", OutlierRule::kIrls}, {"huber", OutlierRule::kIrls},
          {"modified_z", OutlierRule::kModifiedZ}});
  r.Enum("fit", &spec->calib.fit.method,
         {{"lm", FitMethod::kLevenbergMarquardt}, {"gradient_descent", FitMethod::kGradientDescent}});
  r.Enum("motion_model", &spec->motion_kind,
         {{"fitted", RailMotionKind::kFitted}, {"report", RailMotionKind::kReport},
          {"command", RailMotionKind::kCommand}});
  r.Double("gate_probability", &spec->gate_probability, 0.5, 0.999999);
  r.Double("process_noise", &spec->process_noise, 1e-12, 10.0);
  r.Double("process_noise_scale", &spec->process_noise_scale, 1e-6, 1e6);
  r.Double("process_noise_horizon_s", &spec->calib.motion.horizon_s, 0.0, 60.0);
  r.Double("sigma_scale", &spec->sigma_scale, 1e-3, 1e3);
  r.Double("max_equiv_sigma_m", &spec->calib.max_equiv_sigma_m, 1e-3, 10.0);
  r.Bool("compensate_delay", &spec->filter.compensate_delay);
  r.Int("lockout_steps", &spec->filter.lockout_steps, 1, 1000000);
  r.Double("lockout_inflation", &spec->filter.lockout_inflation, 1.0, 1e6);
  r.Enum("init", &spec->filter.init, {{"truth", RailFilterConfig::Init::kTruth},
                                      {"prior", RailFilterConfig::Init::kPrior}});
  r.Double("init_x_m", &spec->filter.init_x_m, -10.0, 10.0);
  if (r.Has("init_sigma_m")) {
    double sigma = 0.0;
    r.Double("init_sigma_m", &sigma, 1e-4, 100.0);
    spec->filter.init_sigma_m = spec->filter.prior_sigma_m = sigma;
  }
  return r.Finish();
}

std::string RowsKey(const std::vector<double>& rows) {
  return rows.empty() ? "all" : Num(rows[0]) + "-" + Num(rows[1]);
}

Expected<std::filesystem::path> Resolve(const FileRef& f, const BuildContext& ctx) {
  auto path = ctx.data.ResolveFile(f.path, f.where);
  if (!path) return path.error();
  if (auto err = ctx.data.VerifyAgainstManifest(*path)) return *err;
  return path;
}

// A parsed log (optionally a row slice), cached by path and rows.
Expected<std::shared_ptr<const RailLog>> LoadLog(const FileRef& f, const BuildContext& ctx) {
  auto path = Resolve(f, ctx);
  if (!path) return path.error();
  const std::string key = "rail-log|" + path->string() + "|" + RowsKey(f.rows);
  return ctx.cache.GetOrBuild<RailLog>(key, [&]() -> Expected<std::shared_ptr<const RailLog>> {
    auto log = ReadRailLog(*path, path->filename().string());
    if (!log) return log.error();
    if (!f.rows.empty()) {
      const auto first = static_cast<std::size_t>(f.rows[0]);
      const auto last = static_cast<std::size_t>(f.rows[1]);
      if (last > log->size() || first + 2 > last)
        return InputError{f.where + "_rows", "rows [" + Num(f.rows[0]) + ", " + Num(f.rows[1]) +
                                                 ") outside the " + std::to_string(log->size()) +
                                                 " rows of " + log->name};
      return std::make_shared<const RailLog>(SliceRailLog(*log, first, last));
    }
    return std::make_shared<const RailLog>(std::move(*log));
  });
}

Expected<std::shared_ptr<const RailModels>> LoadModels(const RailSpec& spec,
                                                       const BuildContext& ctx) {
  if (!spec.models.path.empty()) {
    auto path = Resolve(spec.models, ctx);
    if (!path) return path.error();
    return ctx.cache.GetOrBuild<RailModels>(
        "rail-models-file|" + path->string(), [&]() -> Expected<std::shared_ptr<const RailModels>> {
          std::ifstream in(*path, std::ios::binary);
          std::ostringstream buf;
          buf << in.rdbuf();
          auto m = RailModelsFromJson(buf.str(), path->filename().string());
          if (!m) return m.error();
          return std::make_shared<const RailModels>(std::move(*m));
        });
  }
  auto calib = LoadLog(spec.calibration, ctx);
  if (!calib) return calib.error();
  auto motion = LoadLog(spec.motion, ctx);
  if (!motion) return motion.error();
  const RailCalibrationOptions& o = spec.calib;
  const std::string key = "rail-models|" + spec.calibration.path + "|" + spec.motion.path + "|" +
                          RowsKey(spec.motion.rows) + "|" +
                          std::to_string(static_cast<int>(o.fit.rule)) + "|" +
                          std::to_string(static_cast<int>(o.fit.method)) + "|" +
                          Num(o.motion.horizon_s) + "|" + Num(o.max_equiv_sigma_m);
  return ctx.cache.GetOrBuild<RailModels>(key, [&]() -> Expected<std::shared_ptr<const RailModels>> {
    auto m = CalibrateRail(**calib, **motion, o);
    if (!m) return m.error();
    return std::make_shared<const RailModels>(std::move(*m));
  });
}

}  // namespace

Expected<TrialRunnerPtr> BuildRailPoint(const nlohmann::json& scenario,
                                        const nlohmann::json& filter, const BuildContext& ctx) {
  RailSpec spec;
  if (auto err = ReadScenario(scenario, &spec)) return *err;
  if (auto err = ReadFilter(filter, &spec)) return *err;
  auto run = LoadLog(spec.run, ctx);
  if (!run) return run.error();
  auto models = LoadModels(spec, ctx);
  if (!models) return models.error();

  RailTrialSetup setup;
  setup.run = *run;
  setup.simulated = spec.simulated;
  setup.filter = spec.filter;
  setup.filter.gate_chi2 = ChiSquareQuantile(spec.gate_probability, 1);
  if (spec.motion_kind == (*models)->motion.kind &&
      spec.calib.motion.horizon_s == (*models)->motion.horizon_s) {
    setup.filter.motion = (*models)->motion;
  } else {  // another speed model (or horizon): its own q from the training run
    auto motion_log = LoadLog(spec.motion, ctx);
    if (!motion_log) return motion_log.error();
    RailMotionFitOptions mo = spec.calib.motion;
    mo.kind = spec.motion_kind;
    const std::string key = "rail-motion|" + spec.motion.path + "|" + RowsKey(spec.motion.rows) +
                            "|" + std::to_string(static_cast<int>(mo.kind)) + "|" +
                            Num(mo.horizon_s);
    auto mm = ctx.cache.GetOrBuild<RailMotionModel>(
        key, [&]() -> Expected<std::shared_ptr<const RailMotionModel>> {
          auto m = FitRailMotion(**motion_log, mo);
          if (!m) return m.error();
          return std::make_shared<const RailMotionModel>(*m);
        });
    if (!mm) return mm.error();
    setup.filter.motion = **mm;
  }
  RailMotionModel& fm = setup.filter.motion;
  if (spec.process_noise > 0) fm.q_m2_per_s = fm.q_white_m2_per_s = spec.process_noise;
  fm.q_m2_per_s *= spec.process_noise_scale;
  fm.q_white_m2_per_s *= spec.process_noise_scale;
  fm.gm_sigma_mps *= std::sqrt(spec.process_noise_scale);
  if (spec.sigma_scale != 1.0) {  // a private copy of the models with scaled noise
    auto scaled = std::make_shared<RailModels>(**models);
    for (RailSensorModel& m : scaled->sensors) {
      m.sigma0 *= spec.sigma_scale;
      m.sigma1 *= spec.sigma_scale;
      m.sigma_min *= spec.sigma_scale;
    }
    setup.models = scaled;
  } else {
    setup.models = *models;
  }
  return TrialRunnerPtr(std::make_shared<const RailTrialRunner>(std::move(setup)));
}

}  // namespace mcb
