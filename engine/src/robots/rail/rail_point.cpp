// The rail robot's sweep point: scenario + filter JSON -> a RailTrialRunner (robots/rail/rail_trial.h).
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
//   correlated_errors simulated: each sensor's error shares a Gauss-Markov part over position
//                    (its fitted corr_fraction, corr_length_m; rail_trial.h)       (true)
//   models           a models file written by `mcbench calibrate -o` (instead of fitting;
//                    then outlier_rule/fit below do not apply; the filter's drift_model must be
//                    the one the file was fitted with, else the point is refused)
//
// Filter (at /filter): the rail EKF's fields are the table RailEkfTable() below (the one place
// their ranges and docs are written; defaults are RailSpec's own); `mcbench filters` lists it.
// Lost and converged: RobotLostRule(Robot::kRail). NEES is on position only (dof 1).
#include <cmath>
#include <filesystem>

#include "mcb/core/file_error.h"
#include "mcb/core/file_read.h"
#include "mcb/robots/rail/calib/rail_calibration.h"
#include "mcb/robots/rail/rail_log.h"
#include "mcb/robots/rail/rail_models_json.h"
#include "mcb/robots/rail/rail_trial.h"
#include "mcb/stats/chi_square.h"
#include "runner/bound_params.h"
#include "core/field_reader.h"
#include "robots/rail/rail_point.h"
#include "runner/point_builder.h"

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
  bool correlated_errors = true;
  FileRef run, calibration{kDefaultCalibration, "/scenario/source/calibration", {}},
      motion{kDefaultMotion, "/scenario/source/motion_training", {}}, models;
  RailCalibrationOptions calib;
  RailMotionKind motion_kind = RailMotionKind::kFitted;
  RailFilterConfig filter;
  double gate_probability = 0.99;
  double process_noise = -1.0, process_noise_scale = 1.0, sigma_scale = 1.0;
  double init_sigma_m = RailFilterConfig{}.init_sigma_m;  // read into filter.init/prior_sigma_m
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
    if (s.Has("correlated_errors")) {
      s.Bool("correlated_errors", &spec->correlated_errors);
      if (!spec->simulated)
        s.Fail("correlated_errors", "a simulated source's option; a recorded run has its own errors");
    }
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

BoundTable<RailSpec> RailEkfTable() {
  using P = RailSpec;
  BoundTable<P> t;
  t.NameSet<RailSensor>("sensors", [](P& p) -> std::vector<RailSensor>& { return p.filter.sensors; },
                        {{"sonar1", RailSensor::kSonar1}, {"sonar2", RailSensor::kSonar2},
                         {"ir1", RailSensor::kIr1}, {"ir2", RailSensor::kIr2},
                         {"ir3", RailSensor::kIr3}, {"ir4", RailSensor::kIr4}},
                        "sensors fused; [] = dead reckoning");
  t.Enum<bool>("state", [](P& p) -> bool& { return p.filter.velocity_state; },
               {{"position_velocity", true}, {"position", false}},
               "position_velocity: [x, e], e the speed error as a Gauss-Markov process fitted to "
               "the training drift; position: x only, random-walk q");
  t.Enum<RailFusion>("fusion", [](P& p) -> RailFusion& { return p.filter.fusion; },
                     {{"sequential", RailFusion::kSequential}, {"blue", RailFusion::kBlue}},
                     "sequential: one gated update per sensor; blue: the report's BLUE of "
                     "inverted readings, then one update");
  t.Enum<OutlierRule>("outlier_rule", [](P& p) -> OutlierRule& { return p.calib.fit.rule; },
                      {{"irls", OutlierRule::kIrls}, {"huber", OutlierRule::kIrls},
                       {"modified_z", OutlierRule::kModifiedZ}},
                      "calibration outlier rule: irls (L1, Huber, Tukey; huber is a synonym) or "
                      "modified_z (the report's, |M| > 3.5)");
  t.Enum<FitMethod>("fit", [](P& p) -> FitMethod& { return p.calib.fit.method; },
                    {{"lm", FitMethod::kLevenbergMarquardt},
                     {"gradient_descent", FitMethod::kGradientDescent}},
                    "sensor curve fit: Levenberg-Marquardt, or the report's gradient descent");
  t.Enum<RailMotionKind>("motion_model", [](P& p) -> RailMotionKind& { return p.motion_kind; },
                         {{"fitted", RailMotionKind::kFitted}, {"report", RailMotionKind::kReport},
                          {"command", RailMotionKind::kCommand}},
                         "fitted: gain * u(t - lag); report: (0.77 +/- 0.005 t) u (report Eq. 3); "
                         "command: speed = u");
  t.Double("gate_probability", [](P& p) -> double& { return p.gate_probability; }, 0.5, 0.999999,
           "", "chi-square(1) innovation gate probability (0.99: 6.63)");
  t.Double("process_noise", [](P& p) -> double& { return p.process_noise; }, 1e-12, 10, "m^2/s",
           "overrides the fitted q (position) or white q_w (position_velocity); -1: fitted");
  t.Double("process_noise_scale", [](P& p) -> double& { return p.process_noise_scale; }, 1e-6, 1e6,
           "", "multiplies every process noise variance");
  t.Double("process_noise_horizon_s", [](P& p) -> double& { return p.calib.motion.horizon_s; }, 0,
           60, "s", "drift horizon q is fitted at");
  t.Enum<RailDrift>("drift_model", [](P& p) -> RailDrift& { return p.calib.motion.drift; },
                    {{"absolute", RailDrift::kAbsolute}, {"per_metre", RailDrift::kPerMetre},
                     {"proportional", RailDrift::kProportional}},
                    "position_velocity's fitted drift: absolute (Gauss-Markov speed error in m/s, "
                    "white noise per second); per_metre (plus white noise per metre driven); "
                    "proportional (relative speed error, white per second and per metre); a models file "
                    "must have been fitted with the same one (calibrate --drift-model)");
  t.Double("sigma_scale", [](P& p) -> double& { return p.sigma_scale; }, 1e-3, 1e3, "",
           "multiplies every sensor's fitted sigma(x)");
  t.Double("max_equiv_sigma_m", [](P& p) -> double& { return p.calib.max_equiv_sigma_m; }, 1e-3,
           10, "m", "usable range: sigma(x) / |h'(x)| at most this");
  t.Bool("compensate_delay", [](P& p) -> bool& { return p.filter.compensate_delay; },
         "evaluate delayed sensors at x(t - delay)");
  t.Bool("hold_at_rest", [](P& p) -> bool& { return p.filter.hold_at_rest; },
         "at a standstill (modelled speed 0) hold the belief: no drift, and readings of the "
         "unchanged position repeat the arrival's error (no new information)");
  t.Bool("sensor_correlation", [](P& p) -> bool& { return p.filter.sensor_correlation; },
         "scale a reading's variance for the error it shares with the sensor's last used reading "
         "(fitted correlation over position, error_correlation.h; sequential fusion)");
  t.Bool("sensor_error_state", [](P& p) -> bool& { return p.filter.sensor_error_state; },
         "estimate each sensor's error shared over position (fitted c exp(-|dx|/L)) as a "
         "Gauss-Markov state in travelled distance and subtract it (rail_error_states.h; "
         "sequential fusion)");
  t.Int<int>("lockout_steps", [](P& p) -> int& { return p.filter.lockout_steps; }, 1, 1000000, "",
             "steps with every in-range reading gated out before P is inflated");
  t.Double("lockout_inflation", [](P& p) -> double& { return p.filter.lockout_inflation; }, 1, 1e6,
           "", "factor on P per further locked-out step");
  t.Enum<RailFilterConfig::Init>(
      "init", [](P& p) -> RailFilterConfig::Init& { return p.filter.init; },
      {{"truth", RailFilterConfig::Init::kTruth}, {"prior", RailFilterConfig::Init::kPrior}},
      "truth: the first true position + N(0, init_sigma_m^2) from the trial's init stream; "
      "prior: init_x_m with init_sigma_m (2 m); runs without truth use the prior");
  t.Double("init_x_m", [](P& p) -> double& { return p.filter.init_x_m; }, -10, 10, "m",
           "prior mean of the first position");
  t.Double("init_sigma_m", [](P& p) -> double& { return p.init_sigma_m; }, 1e-4, 100, "m",
           "initial sigma (truth init); also the prior's when given");
  return t;
}

std::optional<InputError> ReadFilter(const nlohmann::json& j, RailSpec* spec) {
  FieldReader r(j, "/filter");
  r.Accept("type");
  const bool has_init_sigma = r.Has("init_sigma_m");
  const bool has_error_state = r.Has("sensor_error_state");
  RailEkfTable().ReadInto(r, spec);
  // sensor_error_state (default on) models the shared error for sequential fusion; the BLUE and
  // sensor_correlation treat it their own way, so there it is off unless asked for (then refused).
  const bool alternative =
      spec->filter.fusion != RailFusion::kSequential || spec->filter.sensor_correlation;
  if (!r.failed() && alternative) {
    if (!has_error_state) {
      spec->filter.sensor_error_state = false;
    } else if (spec->filter.sensor_error_state) {
      if (spec->filter.fusion != RailFusion::kSequential)
        r.Fail("sensor_error_state", "needs \"fusion\": \"sequential\" (the BLUE fuses inverted "
                                     "readings as independent)");
      else
        r.Fail("sensor_error_state", "give either \"sensor_error_state\" or "
                                     "\"sensor_correlation\": both model the same shared error");
    }
  }
  if (has_init_sigma && !r.failed())
    spec->filter.init_sigma_m = spec->filter.prior_sigma_m = spec->init_sigma_m;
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
    if (!log) return AtFieldNamingFile(log.error(), f.where);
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
          auto text = ReadFileBytes(*path, path->filename().string());
          if (!text) return AtFieldNamingFile(text.error(), spec.models.where);
          auto m = RailModelsFromJson(*text, path->filename().string());
          if (!m) return AtFieldNamingFile(m.error(), spec.models.where);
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
                          Num(o.motion.horizon_s) + "|" + Num(o.max_equiv_sigma_m) + "|" +
                          std::to_string(static_cast<int>(o.motion.drift));
  return ctx.cache.GetOrBuild<RailModels>(key, [&]() -> Expected<std::shared_ptr<const RailModels>> {
    auto m = CalibrateRail(**calib, **motion, o);
    if (!m) {  // names the log it could not fit: report it at the field that named that log
      const bool calibration = m.error().where.rfind((*calib)->name, 0) == 0;
      return AtFieldNamingFile(m.error(), calibration ? spec.calibration.where : spec.motion.where);
    }
    return std::make_shared<const RailModels>(std::move(*m));
  });
}

}  // namespace

std::vector<FilterInfo> RailFilterInfos() {
  return {FilterInfo{"rail", "ekf",
                     "EKF over the fitted sensor and motion models with innovation gating",
                     RailEkfTable().Describe(RailSpec{}), "built-in", nullptr, {}}};
}

Expected<TrialRunnerPtr> BuildRailPoint(const nlohmann::json& scenario,
                                        const nlohmann::json& filter, const BuildContext& ctx) {
  RailSpec spec;
  if (auto err = ReadScenario(scenario, &spec)) return *err;
  const FilterRegistry own = ctx.filters ? FilterRegistry() : RegistryOf(RailFilterInfos());
  auto info = ResolveFilterType(filter, "rail", ctx.filters ? *ctx.filters : own);
  if (!info) return info.error();
  // A plugin reads its own table; the scenario (models, prior) stays the built-in's.
  RailEstimatorFactory plugin_factory;
  if (const auto* make = std::any_cast<RailEstimatorMaker>(&(*info)->make_estimator)) {
    std::vector<double> values;
    FieldReader r(filter, "/filter");
    r.Accept("type");
    ReadPluginParams(r, (*info)->params, &values);
    if (auto err = r.Finish()) return *err;
    plugin_factory = (*make)(std::move(values));
  } else if (auto err = ReadFilter(filter, &spec)) {
    return *err;
  }
  auto run = LoadLog(spec.run, ctx);
  if (!run) return run.error();
  auto models = LoadModels(spec, ctx);
  if (!models) return models.error();

  RailTrialSetup setup;
  setup.run = *run;
  setup.simulated = spec.simulated;
  setup.correlated_errors = spec.simulated && spec.correlated_errors;
  setup.filter = spec.filter;
  setup.filter.gate_chi2 = ChiSquareQuantile(spec.gate_probability, 1);
  // A models file's motion was fitted with one drift model; the built-in EKF asks for one
  // (drift_model). Fitted here, the two agree (the fit is keyed by it); a file fitted with
  // another is refused rather than silently used or refitted on another run.
  const RailDrift file_drift = (*models)->motion.drift;
  if (!spec.models.path.empty() && !plugin_factory && file_drift != spec.calib.motion.drift)
    return InputError{"/filter/drift_model",
                      std::string("\"") + RailDriftName(spec.calib.motion.drift) +
                          "\", but the models file " + spec.models.path + " (" +
                          spec.models.where + ") was fitted with \"" + RailDriftName(file_drift) +
                          "\" drift; refit it with `mcbench calibrate --drift-model " +
                          RailDriftName(spec.calib.motion.drift) + " -o FILE` or set " +
                          "\"drift_model\": \"" + RailDriftName(file_drift) + "\""};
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
                            Num(mo.horizon_s) + "|" + std::to_string(static_cast<int>(mo.drift));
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
  fm.q_white_m2_per_m *= spec.process_noise_scale;
  fm.gm_sigma_mps *= std::sqrt(spec.process_noise_scale);
  fm.gm_sigma_rel *= std::sqrt(spec.process_noise_scale);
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
  if (!plugin_factory) {  // the built-in EKF reads its sensors only
    setup.readings_used = 0;
    for (RailSensor s : spec.filter.sensors) setup.readings_used |= 1u << static_cast<int>(s);
  }
  setup.estimator = std::move(plugin_factory);  // empty: the built-in EKF
  return TrialRunnerPtr(std::make_shared<const RailTrialRunner>(std::move(setup)));
}

}  // namespace mcb
