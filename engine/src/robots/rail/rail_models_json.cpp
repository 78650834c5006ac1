#include "mcb/robots/rail/rail_models_json.h"

#include <nlohmann/json.hpp>

#include "core/field_reader.h"

namespace mcb {

std::string RailModelsToJson(const RailModels& models) {
  nlohmann::json j;
  j["version"] = 1;
  j["calibration_file"] = models.calibration_file;
  j["motion_file"] = models.motion_file;
  j["options"] = models.options;
  for (const RailSensorModel& m : models.sensors) {
    nlohmann::json s;
    s["curve"] = m.curve == RailCurve::kInverse ? "inverse" : "polynomial";
    s["params"] = m.params;
    s["sigma0"] = m.sigma0;
    s["sigma1"] = m.sigma1;
    s["sigma_min"] = m.sigma_min;
    s["usable_m"] = {m.usable_lo_m, m.usable_hi_m};
    s["outlier_rate"] = m.outlier_rate;
    s["outlier_quantiles"] = m.outlier_quantiles;
    s["delay_s"] = m.delay_s;
    s["fit_rms"] = m.fit_rms;
    s["corr_fraction"] = m.corr_fraction;
    s["corr_length_m"] = m.corr_length_m;
    s["inliers"] = m.inliers;
    s["samples"] = m.samples;
    j["sensors"][std::string(RailSensorName(m.sensor))] = s;
  }
  const RailMotionModel& mm = models.motion;
  j["motion"] = {{"kind", mm.kind == RailMotionKind::kFitted   ? "fitted"
                          : mm.kind == RailMotionKind::kReport ? "report"
                                                               : "command"},
                 {"gain", mm.gain},
                 {"lag_s", mm.lag_s},
                 {"q_m2_per_s", mm.q_m2_per_s},
                 {"horizon_s", mm.horizon_s},
                 {"residual_rms_mps", mm.residual_rms_mps},
                 {"gm_tau_s", mm.gm_tau_s},
                 {"gm_sigma_mps", mm.gm_sigma_mps},
                 {"q_white_m2_per_s", mm.q_white_m2_per_s},
                 {"gm_sigma_rel", mm.gm_sigma_rel},
                 {"q_white_m2_per_m", mm.q_white_m2_per_m},
                 {"drift", RailDriftName(mm.drift)},
                 {"wall_stop_m", mm.wall_stop_m},
                 {"far_stop_m", mm.far_stop_m},
                 {"step_sigma_per_mps", mm.step_sigma_per_mps}};
  return j.dump(2) + "\n";
}

Expected<RailModels> RailModelsFromJson(std::string_view text, const std::string& where) {
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    return InputError{where, "not a JSON object (expected a models file from mcbench calibrate)",
                      "bad_data"};
  RailModels models;
  FieldReader root(j, "");
  std::int64_t version = 1;
  root.Int("version", &version, 1, 1, true);
  root.String("calibration_file", &models.calibration_file);
  root.String("motion_file", &models.motion_file);
  root.String("options", &models.options);
  root.Object("sensors", [&](FieldReader& sensors) {
    for (int i = 0; i < kRailSensorCount; ++i) {
      RailSensorModel& m = models.sensors[i];
      m.sensor = static_cast<RailSensor>(i);
      sensors.Object(RailSensorName(m.sensor), [&](FieldReader& s) {
        s.Enum("curve", &m.curve, {{"polynomial", RailCurve::kPolynomial},
                                   {"inverse", RailCurve::kInverse}}, true);
        s.DoubleList("params", &m.params, 0, -1e9, 1e9, true);
        if (m.curve == RailCurve::kInverse && m.params.size() != 4)
          s.Fail("params", "an inverse curve has 4 parameters, got " +
                               std::to_string(m.params.size()));
        if (m.curve == RailCurve::kPolynomial && (m.params.empty() || m.params.size() > 8))
          s.Fail("params", "a polynomial has 1 to 8 coefficients");
        s.Double("sigma0", &m.sigma0, -10, 10, true);
        s.Double("sigma1", &m.sigma1, -10, 10, true);
        s.Double("sigma_min", &m.sigma_min, 1e-9, 10, true);
        std::vector<double> usable;
        s.DoubleList("usable_m", &usable, 2, -10, 10, true);
        s.Double("outlier_rate", &m.outlier_rate, 0, 1, true);
        s.DoubleList("outlier_quantiles", &m.outlier_quantiles, 0, -1e6, 1e6, true);
        s.Double("delay_s", &m.delay_s, 0, 10, true);
        s.Double("fit_rms", &m.fit_rms, 0, 1e6);
        s.Double("corr_fraction", &m.corr_fraction, 0, 1);  // optional: older files have none
        s.Double("corr_length_m", &m.corr_length_m, 0, 100);
        s.Int("inliers", &m.inliers, 0, 1 << 30);
        s.Int("samples", &m.samples, 0, 1 << 30);
        if (usable.size() == 2) {
          m.usable_lo_m = usable[0];
          m.usable_hi_m = usable[1];
        }
      }, true);
    }
  }, true);
  root.Object("motion", [&](FieldReader& mr) {
    RailMotionModel& mm = models.motion;
    mr.Enum("kind", &mm.kind, {{"fitted", RailMotionKind::kFitted},
                               {"report", RailMotionKind::kReport},
                               {"command", RailMotionKind::kCommand}}, true);
    mr.Double("gain", &mm.gain, 0, 10, true);
    mr.Double("lag_s", &mm.lag_s, 0, 10, true);
    mr.Double("q_m2_per_s", &mm.q_m2_per_s, 1e-15, 10, true);
    mr.Double("horizon_s", &mm.horizon_s, 0, 100);
    mr.Double("residual_rms_mps", &mm.residual_rms_mps, 0, 100);
    mr.Double("gm_tau_s", &mm.gm_tau_s, 1e-6, 1e6, true);
    mr.Double("gm_sigma_mps", &mm.gm_sigma_mps, 0, 10, true);
    mr.Double("q_white_m2_per_s", &mm.q_white_m2_per_s, 0, 10, true);
    // Optional: files written before the speed-proportional drift have the absolute one.
    mr.Double("gm_sigma_rel", &mm.gm_sigma_rel, 0, 10);
    mr.Double("q_white_m2_per_m", &mm.q_white_m2_per_m, 0, 10);
    // Optional: files written before it have the drift their fields imply.
    mm.drift = mm.gm_sigma_rel > 0.0     ? RailDrift::kProportional
               : mm.q_white_m2_per_m > 0 ? RailDrift::kPerMetre
                                         : RailDrift::kAbsolute;
    mr.Enum("drift", &mm.drift, {{"absolute", RailDrift::kAbsolute},
                                 {"per_metre", RailDrift::kPerMetre},
                                 {"proportional", RailDrift::kProportional}});
    mr.Double("wall_stop_m", &mm.wall_stop_m, -10, 10, true);
    mr.Double("far_stop_m", &mm.far_stop_m, -10, 100, true);
    mr.Double("step_sigma_per_mps", &mm.step_sigma_per_mps, 0, 100, true);
  }, true);
  if (auto err = root.Finish()) return InputError{where + " " + err->where, err->message, "bad_data"};
  return models;
}

}  // namespace mcb
