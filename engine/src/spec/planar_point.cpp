// The planar sweep point: {"robot": "planar", "source": ...} + a filter spec -> a TrialRunner.
// The scenario half is BuildPlanarSource (planar_source_builder.h); this file parses the filter.
//
// Filter fields (JSON pointer /filter; every field optional unless noted; each is a plain
// number, enum or bool so that a sweep can set it by dotted path, e.g. filter.particles):
//
// {"type": "particle"}  Monte Carlo localisation against the beacon map
//   particles            int      1000        1 .. 1000000 (the maximum when adaptive)
//   init.type            enum     "pose"      "pose" (around the first reference pose) | "global"
//                                             (uniform over the lab map's free space, or the
//                                             beacon bounds grown by init.margin_m without a map)
//   init.sigma           [3]      [0.1, 0.1, 0.05]   m, m, rad (pose init)
//   init.margin_m        number   1.0         m (global init without a map)
//   motion_model         enum     "combined"  "odometry" | "velocity" | "combined" (odometry,
//                                             velocity on a step whose odometry disagrees with
//                                             the commands by more than the gates)
//   alpha1 .. alpha4     number   0.0005 0.0005 0.0005 0.0001   Thrun Table 5.6 (variance form)
//   rot_floor_rad        number   0.002       per-step rotation noise floor (std dev)
//   trans_floor_m        number   0.002       per-step translation noise floor (std dev)
//   velocity_alpha1 .. velocity_alpha6  number  0.05 0.01 0.05 0.05 0.01 0.01  (Table 5.3)
//   velocity_floor_mps, velocity_floor_radps  number  0.01, 0.01
//   motion_gate_m        number   0.3         combined model: translation gate per step
//   motion_gate_rad      number   0.6         combined model: rotation gate per step
//   range_sigma_m        number   0.07        range noise at 1 m
//   bearing_sigma_rad    number   0.05        bearing noise at 1 m
//   orientation_sigma_rad number  0.3         beacon orientation noise at 1 m
//   use_orientation      bool     false       weigh the beacon's measured orientation too
//   sigma_grows_with_range bool   true        sigma * max(range, sigma_min_range_m) / 1 m
//   sigma_min_range_m    number   1.0
//   loglik_floor         number   -12.5       robust floor of each sighting's log-likelihood
//   max_range_m          number   8.0         sightings farther away are rejected
//   weighting            enum     "all"       "all" sightings | "closest" (the report's variant)
//   resampling           enum     "systematic"  "multinomial" | "stratified" | "systematic" |
//                                             "residual"
//   resample_threshold   number   0.5         resample when ESS < this * N (0 .. 1; 1: always)
//   recovery             enum     "augmented" "none" | "spread" (the report's) | "augmented"
//   collapse_loglik      number   -8.0        spread: trigger, best per-sighting log-likelihood
//   spread_radius_m      number   1.0         spread: disc radius around the last estimate
//   spread_heading_rad   number   0.5         spread: heading half-width
//   alpha_slow, alpha_fast number 0.001, 0.1  augmented MCL averages (Thrun Table 8.3)
//   max_injection        number   0.25        augmented: cap on the fraction injected per step
//   injection            enum     "sightings" "sightings" (poses consistent with a sighting) |
//                                             "uniform" (free space)
//   injection_bearing_sigma_rad number 0.3    spread of sighting-based poses about the beacon
//   adaptive             bool     false       KLD-sampling (Fox 2003); particles is the maximum
//   kld_epsilon, kld_z   number   0.05, 2.33
//   min_particles        int      200         KLD lower bound (<= particles)
//   kld_bin_m, kld_bin_rad number 0.25, 0.25  KLD histogram bin edges
//
// {"type": "ekf"}  EKF localisation with known beacon identities
//   motion_model ("odometry" | "combined", default "combined"), alpha1..alpha4, rot_floor_rad,
//   trans_floor_m, velocity_alpha1..6, velocity_floor_*, motion_gate_m/_rad, range_sigma_m,
//   bearing_sigma_rad, orientation_sigma_rad, use_orientation, sigma_grows_with_range,
//   sigma_min_range_m, max_range_m: as above (same defaults);
//   gate_nis             number   13.8        chi-square gate per sighting (2 dof: 99.9%)
//   init.type            enum     "pose"      (only "pose"), init.sigma as above
#include <cstdint>
#include <memory>
#include <string>

#include "mcb/filters/planar_trial.h"
#include "spec/field_reader.h"
#include "spec/planar_source_builder.h"
#include "spec/point_builder.h"

namespace mcb {

namespace {

constexpr int kMaxParticles = 1000000;

void ReadMotion(FieldReader& r, MotionModelParams* m, bool allow_velocity) {
  if (allow_velocity) {
    r.Enum("motion_model", &m->type,
           {{"odometry", MotionModelType::kOdometry},
            {"velocity", MotionModelType::kVelocity},
            {"combined", MotionModelType::kCombined}});
  } else {
    r.Enum("motion_model", &m->type,
           {{"odometry", MotionModelType::kOdometry}, {"combined", MotionModelType::kCombined}});
  }
  OdometryNoise& o = m->odometry;
  r.Double("alpha1", &o.alpha1, 0.0, 10.0);
  r.Double("alpha2", &o.alpha2, 0.0, 10.0);
  r.Double("alpha3", &o.alpha3, 0.0, 10.0);
  r.Double("alpha4", &o.alpha4, 0.0, 10.0);
  r.Double("rot_floor_rad", &o.rot_floor_rad, 0.0, 1.0);
  r.Double("trans_floor_m", &o.trans_floor_m, 0.0, 1.0);
  VelocityNoise& v = m->velocity;
  r.Double("velocity_alpha1", &v.alpha1, 0.0, 10.0);
  r.Double("velocity_alpha2", &v.alpha2, 0.0, 10.0);
  r.Double("velocity_alpha3", &v.alpha3, 0.0, 10.0);
  r.Double("velocity_alpha4", &v.alpha4, 0.0, 10.0);
  r.Double("velocity_alpha5", &v.alpha5, 0.0, 10.0);
  r.Double("velocity_alpha6", &v.alpha6, 0.0, 10.0);
  r.Double("velocity_floor_mps", &v.v_floor_mps, 0.0, 10.0);
  r.Double("velocity_floor_radps", &v.w_floor_radps, 0.0, 10.0);
  r.Double("motion_gate_m", &m->gate_trans_m, 0.0, 100.0);
  r.Double("motion_gate_rad", &m->gate_rot_rad, 0.0, 10.0);
}

void ReadSensor(FieldReader& r, BeaconSensorParams* s, bool particle) {
  r.Double("range_sigma_m", &s->range_sigma_m, 1e-6, 100.0);
  r.Double("bearing_sigma_rad", &s->bearing_sigma_rad, 1e-6, 10.0);
  r.Double("orientation_sigma_rad", &s->heading_sigma_rad, 1e-6, 10.0);
  r.Bool("use_orientation", &s->use_orientation);
  r.Bool("sigma_grows_with_range", &s->sigma_grows_with_range);
  r.Double("sigma_min_range_m", &s->sigma_min_range_m, 1e-3, 100.0);
  r.Double("max_range_m", &s->max_range_m, 0.0, 1000.0);
  if (!particle) return;
  r.Double("loglik_floor", &s->loglik_floor, -1e6, 0.0);
  r.Enum("weighting", &s->weighting,
         {{"all", SightingWeighting::kAll}, {"closest", SightingWeighting::kClosest}});
}

void ReadInit(FieldReader& r, InitParams* init, bool allow_global) {
  r.Object("init", [&](FieldReader& i) {
    if (allow_global) {
      i.Enum("type", &init->type, {{"pose", InitType::kPose}, {"global", InitType::kGlobal}});
    } else {
      i.Enum("type", &init->type, {{"pose", InitType::kPose}});
    }
    std::vector<double> sigma;
    i.DoubleList("sigma", &sigma, 3, 0.0, 100.0);
    if (sigma.size() == 3) init->sigma = {sigma[0], sigma[1], sigma[2]};
    if (allow_global) i.Double("margin_m", &init->margin_m, 0.0, 1000.0);
  });
}

Expected<ParticleFilterParams> ReadParticleFilter(const nlohmann::json& filter) {
  ParticleFilterParams p;
  FieldReader r(filter, "/filter");
  r.Accept("type");
  r.Int("particles", &p.particles, 1, kMaxParticles);
  ReadInit(r, &p.init, true);
  ReadMotion(r, &p.motion, true);
  ReadSensor(r, &p.sensor, true);
  r.Enum("resampling", &p.resampling,
         {{"multinomial", ResamplingScheme::kMultinomial},
          {"stratified", ResamplingScheme::kStratified},
          {"systematic", ResamplingScheme::kSystematic},
          {"residual", ResamplingScheme::kResidual}});
  r.Double("resample_threshold", &p.resample_threshold, 0.0, 1.0);
  RecoveryParams& rec = p.recovery;
  r.Enum("recovery", &rec.type,
         {{"none", RecoveryType::kNone},
          {"spread", RecoveryType::kSpread},
          {"augmented", RecoveryType::kAugmented}});
  r.Double("collapse_loglik", &rec.collapse_loglik, -1e6, 0.0);
  r.Double("spread_radius_m", &rec.spread_radius_m, 0.0, 100.0);
  r.Double("spread_heading_rad", &rec.spread_heading_rad, 0.0, 3.2);
  r.Double("alpha_slow", &rec.alpha_slow, 0.0, 1.0);
  r.Double("alpha_fast", &rec.alpha_fast, 0.0, 1.0);
  r.Double("max_injection", &rec.max_injection, 0.0, 1.0);
  r.Enum("injection", &rec.injection,
         {{"sightings", InjectionType::kSightings}, {"uniform", InjectionType::kUniform}});
  r.Double("injection_bearing_sigma_rad", &rec.injection_bearing_sigma_rad, 0.0, 10.0);
  KldParams& k = p.adaptive;
  r.Bool("adaptive", &k.enabled);
  r.Double("kld_epsilon", &k.epsilon, 1e-4, 1.0);
  r.Double("kld_z", &k.z_quantile, 0.0, 10.0);
  r.Int("min_particles", &k.min_particles, 1, kMaxParticles);
  r.Double("kld_bin_m", &k.bin_xy_m, 1e-3, 100.0);
  r.Double("kld_bin_rad", &k.bin_heading_rad, 1e-3, 10.0);
  if (!r.failed() && rec.alpha_slow >= rec.alpha_fast && rec.type == RecoveryType::kAugmented)
    r.Fail("alpha_slow", "alpha_slow = " + Num(rec.alpha_slow) + " must be < alpha_fast = " +
                             Num(rec.alpha_fast) + " (augmented MCL, Thrun Table 8.3)");
  if (!r.failed() && k.enabled && k.min_particles > p.particles)
    r.Fail("min_particles", "min_particles = " + std::to_string(k.min_particles) +
                                " must be <= particles = " + std::to_string(p.particles));
  if (auto err = r.Finish()) return *err;
  return p;
}

Expected<PlanarEkfParams> ReadEkf(const nlohmann::json& filter) {
  PlanarEkfParams p;
  FieldReader r(filter, "/filter");
  r.Accept("type");
  ReadMotion(r, &p.motion, false);
  ReadSensor(r, &p.sensor, false);
  r.Double("gate_nis", &p.gate_nis, 0.0, 1e9);
  InitParams init;
  init.sigma = p.init_sigma;
  ReadInit(r, &init, false);
  p.init_sigma = init.sigma;
  if (auto err = r.Finish()) return *err;
  return p;
}

}  // namespace

Expected<TrialRunnerPtr> BuildPlanarPoint(const nlohmann::json& scenario,
                                          const nlohmann::json& filter, const BuildContext& ctx) {
  if (!filter.is_object())
    return InputError{"/filter", "expected an object, got " + JsonTypeName(filter)};
  std::string type;
  {
    FieldReader r(filter, "/filter");
    r.String("type", &type, true);
    if (r.failed()) return *r.Finish();
  }
  if (type != "particle" && type != "ekf") {
    std::string msg = "unknown filter type \"" + type +
                      "\" for the planar robot; expected one of \"particle\", \"ekf\"";
    if (auto near = ClosestMatch(type, {"particle", "ekf"}); !near.empty())
      msg += " (did you mean \"" + near + "\"?)";
    return InputError{"/filter/type", msg};
  }
  // Parse the filter before loading data, so a bad filter fails fast.
  if (type == "particle") {
    auto params = ReadParticleFilter(filter);
    if (!params) return params.error();
    auto source = BuildPlanarSource(scenario, ctx);
    if (!source) return source.error();
    return MakePlanarParticleTrialRunner(*source, *params);
  }
  auto params = ReadEkf(filter);
  if (!params) return params.error();
  auto source = BuildPlanarSource(scenario, ctx);
  if (!source) return source.error();
  return MakePlanarEkfTrialRunner(*source, *params);
}

}  // namespace mcb
