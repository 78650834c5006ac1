// The planar sweep point: {"robot": "planar", "source": ...} + a filter spec -> a TrialRunner.
// The scenario half is BuildPlanarSource (planar_source_builder.h); this file holds the planar
// filters' parameter tables (PlanarFilterTables below: the one place their fields, ranges and
// docs are written; defaults are the parameter structs' own) and builds the runner.
// `mcbench filters` lists the tables; the README's filter tables are generated from them.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "mcb/robots/planar/laser_simulator.h"
#include "mcb/robots/planar/likelihood_field.h"
#include "mcb/robots/planar/planar_trial.h"
#include "runner/bound_params.h"
#include "core/field_reader.h"
#include "robots/planar/grid_mapping_point.h"
#include "robots/planar/rbpf_slam_point.h"
#include "robots/planar/planar_source_builder.h"
#include "robots/planar/planar_point.h"
#include "runner/point_builder.h"

namespace mcb {

namespace {

constexpr int kMaxParticles = 1000000;

template <class P>
void AddMotion(BoundTable<P>& t, std::function<MotionModelParams&(P&)> m, bool allow_velocity) {
  if (allow_velocity) {
    t.template Enum<MotionModelType>(
        "motion_model", [m](P& p) -> MotionModelType& { return m(p).type; },
        {{"odometry", MotionModelType::kOdometry},
         {"velocity", MotionModelType::kVelocity},
         {"combined", MotionModelType::kCombined}},
        "odometry, velocity (commands), or combined: velocity on a step whose odometry "
        "disagrees with the commands by more than the motion gates");
  } else {
    t.template Enum<MotionModelType>(
        "motion_model", [m](P& p) -> MotionModelType& { return m(p).type; },
        {{"odometry", MotionModelType::kOdometry}, {"combined", MotionModelType::kCombined}},
        "odometry, or combined: velocity on a step whose odometry disagrees with the commands");
  }
  const char* alpha_doc[] = {"rotation noise from rotation (Thrun Table 5.6, variance form)",
                             "rotation noise from translation", "translation noise from translation",
                             "translation noise from rotation"};
  t.Double("alpha1", [m](P& p) -> double& { return m(p).odometry.alpha1; }, 0, 10, "", alpha_doc[0]);
  t.Double("alpha2", [m](P& p) -> double& { return m(p).odometry.alpha2; }, 0, 10, "", alpha_doc[1]);
  t.Double("alpha3", [m](P& p) -> double& { return m(p).odometry.alpha3; }, 0, 10, "", alpha_doc[2]);
  t.Double("alpha4", [m](P& p) -> double& { return m(p).odometry.alpha4; }, 0, 10, "", alpha_doc[3]);
  t.Double("rot_floor_rad", [m](P& p) -> double& { return m(p).odometry.rot_floor_rad; }, 0, 1,
           "rad", "per-step rotation noise floor (std dev)");
  t.Double("trans_floor_m", [m](P& p) -> double& { return m(p).odometry.trans_floor_m; }, 0, 1,
           "m", "per-step translation noise floor (std dev)");
  t.Double("odometry_translation_bias", [m](P& p) -> double& { return m(p).odometry.translation_bias; },
           -0.5, 0.5, "", "odometry reports (1 + this) x the true translation; taken out of each increment");
  t.Double("odometry_rotation_bias", [m](P& p) -> double& { return m(p).odometry.rotation_bias; }, -0.5, 0.5,
           "", "odometry reports (1 + this) x the true rotations; taken out of each increment");
  t.Double("velocity_alpha1", [m](P& p) -> double& { return m(p).velocity.alpha1; }, 0, 10, "",
           "velocity model noise (Thrun Table 5.3)");
  t.Double("velocity_alpha2", [m](P& p) -> double& { return m(p).velocity.alpha2; }, 0, 10, "",
           "velocity model noise");
  t.Double("velocity_alpha3", [m](P& p) -> double& { return m(p).velocity.alpha3; }, 0, 10, "",
           "velocity model noise");
  t.Double("velocity_alpha4", [m](P& p) -> double& { return m(p).velocity.alpha4; }, 0, 10, "",
           "velocity model noise");
  t.Double("velocity_alpha5", [m](P& p) -> double& { return m(p).velocity.alpha5; }, 0, 10, "",
           "velocity model noise (final rotation)");
  t.Double("velocity_alpha6", [m](P& p) -> double& { return m(p).velocity.alpha6; }, 0, 10, "",
           "velocity model noise (final rotation)");
  t.Double("velocity_floor_mps", [m](P& p) -> double& { return m(p).velocity.v_floor_mps; }, 0,
           10, "m/s", "velocity model speed noise floor");
  t.Double("velocity_floor_radps", [m](P& p) -> double& { return m(p).velocity.w_floor_radps; },
           0, 10, "rad/s", "velocity model turn-rate noise floor");
  t.Double("motion_gate_m", [m](P& p) -> double& { return m(p).gate_trans_m; }, 0, 100, "m",
           "combined model: odometry/command translation disagreement gate per step");
  t.Double("motion_gate_rad", [m](P& p) -> double& { return m(p).gate_rot_rad; }, 0, 10, "rad",
           "combined model: rotation disagreement gate per step");
  t.Double("odometry_v_scale", [m](P& p) -> double& { return m(p).rate.v_scale; }, 0, 10, "",
           "velocity odometry (MRCLAM): factor on the measured forward speed");
  t.Double("odometry_w_scale", [m](P& p) -> double& { return m(p).rate.w_scale; }, 0, 10, "",
           "velocity odometry: factor on the measured turn rate");
  t.Double("odometry_q_v", [m](P& p) -> double& { return m(p).rate.q_v_m2ps; }, 0, 10, "m^2/s",
           "velocity odometry: forward displacement noise per unit time");
  t.Double("odometry_q_w", [m](P& p) -> double& { return m(p).rate.q_w_rad2ps; }, 0, 10,
           "rad^2/s", "velocity odometry: turn noise per unit time");
  t.Double("odometry_forward_per_rad", [m](P& p) -> double& { return m(p).rate.forward_per_rad; },
           -10, 10, "m/rad", "velocity odometry: forward displacement per radian turned");
  t.Double("odometry_turn_per_m", [m](P& p) -> double& { return m(p).rate.turn_per_m; }, -10, 10,
           "rad/m", "velocity odometry: heading drift per metre driven (unequal wheels)");
}

template <class P>
void AddSensor(BoundTable<P>& t, std::function<BeaconSensorParams&(P&)> s, bool particle) {
  t.Double("range_sigma_m", [s](P& p) -> double& { return s(p).range_sigma_m; }, 1e-6, 100, "m",
           "range noise at 1 m");
  t.Double("bearing_sigma_rad", [s](P& p) -> double& { return s(p).bearing_sigma_rad; }, 1e-6, 10,
           "rad", "bearing noise at 1 m");
  t.Double("orientation_sigma_rad", [s](P& p) -> double& { return s(p).heading_sigma_rad; }, 1e-6,
           10, "rad", "beacon orientation noise at 1 m");
  t.Double("range_sigma_per_m", [s](P& p) -> double& { return s(p).range_sigma_per_m; }, 0, 10, "m/m",
           "added to the range sigma per m of range (sigma = a + b r with growth off)");
  t.Double("bearing_sigma_per_m", [s](P& p) -> double& { return s(p).bearing_sigma_per_m; }, 0, 10,
           "rad/m", "added to the bearing sigma per m of range");
  t.Double("orientation_sigma_per_m", [s](P& p) -> double& { return s(p).heading_sigma_per_m; }, 0, 10,
           "rad/m", "added to the orientation sigma per m of range");
  t.Bool("use_orientation", [s](P& p) -> bool& { return s(p).use_orientation; },
         "weigh the beacon's measured orientation too");
  t.Bool("sigma_grows_with_range", [s](P& p) -> bool& { return s(p).sigma_grows_with_range; },
         "sigma * max(range, sigma_min_range_m) / 1 m");
  t.Double("sigma_min_range_m", [s](P& p) -> double& { return s(p).sigma_min_range_m; }, 1e-3, 100,
           "m", "range below which sigma stops shrinking");
  t.Double("max_range_m", [s](P& p) -> double& { return s(p).max_range_m; }, 0, 1000, "m",
           "sightings farther away are rejected");
  t.Bool("bearing_grows_with_range", [s](P& p) -> bool& { return s(p).bearing_grows_with_range; },
         "the bearing sigma grows with range too (false: constant)");
  t.Double("range_bias_m", [s](P& p) -> double& { return s(p).range_bias_m; }, -10, 10, "m",
           "subtracted from every measured range");
  t.Double("bearing_bias_rad", [s](P& p) -> double& { return s(p).bearing_bias_rad; }, -1, 1,
           "rad", "subtracted from every measured bearing");
  if (!particle) return;
  t.Double("loglik_floor", [s](P& p) -> double& { return s(p).loglik_floor; }, -1e6, 0, "",
           "robust floor of each sighting's log-likelihood");
  t.template Enum<SightingWeighting>(
      "weighting", [s](P& p) -> SightingWeighting& { return s(p).weighting; },
      {{"all", SightingWeighting::kAll}, {"closest", SightingWeighting::kClosest}},
      "weigh all sightings, or only the closest (the report's variant)");
}

BoundTable<ParticleFilterParams> ParticleTable() {
  using P = ParticleFilterParams;
  BoundTable<P> t;
  t.Int<int>("particles", [](P& p) -> int& { return p.particles; }, 1, kMaxParticles, "",
             "particle count (the maximum when adaptive)");
  t.Enum<PlanarSensors>("sensors", [](P& p) -> PlanarSensors& { return p.sensors; },
                        {{"beacons", PlanarSensors::kBeacons},
                         {"laser", PlanarSensors::kLaser},
                         {"both", PlanarSensors::kBoth}},
                        "what the update weighs: the beacon sightings, the simulated laser's scans "
                        "(likelihood field; a source with \"laser\", e.g. lab-laser), or both");
  t.Double("laser.z_hit", [](P& p) -> double& { return p.laser.z_hit; }, 0, 1000, "",
           "likelihood field: weight of the Gaussian hit term (Thrun Table 6.3; nav2's 0.5)");
  t.Double("laser.z_rand", [](P& p) -> double& { return p.laser.z_rand; }, 0, 1000, "",
           "likelihood field: weight of the uniform random term, z_rand / max range (nav2's 0.5)");
  t.Double("laser.sigma_hit_m", [](P& p) -> double& { return p.laser.sigma_hit_m; }, 1e-4, 100, "m",
           "likelihood field: sigma of the hit term's Gaussian in the end point's distance to the "
           "nearest occupied cell (nav2's 0.2)");
  t.Int<int>("laser.max_beams", [](P& p) -> int& { return p.laser.max_beams; }, 1, 100000, "",
             "likelihood field: beams weighed per scan, evenly subsampled as nav2 does (nav2's 60)");
  t.Enum<InitType>("init.type", [](P& p) -> InitType& { return p.init.type; },
                   {{"pose", InitType::kPose}, {"global", InitType::kGlobal}},
                   "pose: around the first reference pose; global: uniform over the lab map's "
                   "free space (the beacon bounds grown by init.margin_m without a map)");
  t.DoubleArray<3>("init.sigma", [](P& p) -> std::array<double, 3>& { return p.init.sigma; }, 0,
                   100, "m, m, rad", "pose init spread (x, y, heading)");
  t.Double("init.margin_m", [](P& p) -> double& { return p.init.margin_m; }, 0, 1000, "m",
           "global init without a map: margin around the beacons");
  AddMotion<P>(t, [](P& p) -> MotionModelParams& { return p.motion; }, true);
  AddSensor<P>(t, [](P& p) -> BeaconSensorParams& { return p.sensor; }, true);
  t.Bool("fitted_noise", [](P& p) -> bool& { return p.fitted_noise; },
         "on a source that fits its noise (MRCLAM): sensor sigmas and biases, loglik_floor and "
         "the velocity odometry's fields from the fit (held out: the other robots by default)");
  t.Double("fitted_sensor_scale", [](P& p) -> double& { return p.fitted_sensor_scale; }, 0.01, 100,
           "", "fitted_noise: factor on the fitted sensor sigmas");
  t.Double("fitted_motion_scale", [](P& p) -> double& { return p.fitted_motion_scale; }, 0.01,
           1e4, "", "fitted_noise: factor on the fitted odometry noise variances");
  t.Bool("fitted_correlation", [](P& p) -> bool& { return p.fitted_correlation; },
         "fitted_noise: weigh repeated sightings of a landmark by the fitted serial correlation "
         "of its errors (variance times 1 + 2 f q / (1 - q)); false: as independent");
  t.Bool("fitted_turn_noise", [](P& p) -> bool& { return p.fitted_turn_noise; },
         "fitted_noise: the turn noise per second plus per radian turned, fitted jointly; false: "
         "per second only");
  t.Enum<CorrelationModel>(
      "correlation_model", [](P& p) -> CorrelationModel& { return p.correlation_model; },
      {{"discount", CorrelationModel::kDiscount}, {"state", CorrelationModel::kState}},
      "fitted_correlation: discount (variance times that factor) or state (each landmark's "
      "correlated range and bearing error as an AR(1) in the filter state)");
  t.Bool("camera_range_state", [](P& p) -> bool& { return p.camera_range_state; },
         "fitted_noise, range-bearing sightings: estimate the camera's range offset and scale as "
         "a state shared by the particles (prior: the fit robots' robot-to-robot spread); false: "
         "the fit's pooled bias only");
  t.Double("camera_time_s", [](P& p) -> double& { return p.camera_time_s; }, 0, 1e6, "s",
           "camera_range_state: time constant of the offset and scale (0: constant)");
  t.Double("camera_prior_scale", [](P& p) -> double& { return p.camera_prior_scale; }, 0, 100, "",
           "camera_range_state: factor on the fitted robot-to-robot spread (the prior's sigma)");
  t.Enum<ResamplingScheme>("resampling", [](P& p) -> ResamplingScheme& { return p.resampling; },
                           {{"multinomial", ResamplingScheme::kMultinomial},
                            {"stratified", ResamplingScheme::kStratified},
                            {"systematic", ResamplingScheme::kSystematic},
                            {"residual", ResamplingScheme::kResidual}},
                           "resampling scheme");
  t.Double("resample_threshold", [](P& p) -> double& { return p.resample_threshold; }, 0, 1, "",
           "resample when ESS < this * N (1: every step)");
  t.Double("regularization", [](P& p) -> double& { return p.regularization; }, 0, 10, "",
           "after resampling, jitter by this times the optimal kernel bandwidth (Musso et al. 2001); "
           "0: off");
  t.Bool("tempering", [](P& p) -> bool& { return p.tempering; },
         "progressive correction (Oudjane and Musso 2000): a step whose sightings would take the "
         "ESS below resample_threshold * N applies their likelihood in stages that keep it there, "
         "resampling and regularising between them (needs regularization > 0; not with "
         "correlation_model state or the laser); false: in one go");
  t.Int<int>("variance_lag", [](P& p) -> int& { return p.variance_lag; }, 0, 1000, "resamplings",
             "reported covariance: the set's spread plus the Monte Carlo covariance of its mean, "
             "from the particles' common ancestors this many resamplings back (Olsson and Douc "
             "2019); 0: the spread alone");
  t.Enum<RecoveryType>("recovery", [](P& p) -> RecoveryType& { return p.recovery.type; },
                       {{"none", RecoveryType::kNone},
                        {"spread", RecoveryType::kSpread},
                        {"augmented", RecoveryType::kAugmented}},
                       "augmented MCL (Thrun Table 8.3), none, or spread (the report's)");
  t.Double("collapse_loglik", [](P& p) -> double& { return p.recovery.collapse_loglik; }, -1e6, 0,
           "", "spread: trigger, best per-sighting log-likelihood");
  t.Double("spread_radius_m", [](P& p) -> double& { return p.recovery.spread_radius_m; }, 0, 100,
           "m", "spread: disc radius around the last estimate");
  t.Double("spread_heading_rad", [](P& p) -> double& { return p.recovery.spread_heading_rad; }, 0,
           3.2, "rad", "spread: heading half-width");
  t.Double("alpha_slow", [](P& p) -> double& { return p.recovery.alpha_slow; }, 0, 1, "",
           "augmented: slow likelihood average (< alpha_fast)");
  t.Double("alpha_fast", [](P& p) -> double& { return p.recovery.alpha_fast; }, 0, 1, "",
           "augmented: fast likelihood average");
  t.Double("max_injection", [](P& p) -> double& { return p.recovery.max_injection; }, 0, 1, "",
           "augmented: cap on the fraction injected per step");
  t.Enum<InjectionType>("injection", [](P& p) -> InjectionType& { return p.recovery.injection; },
                        {{"sightings", InjectionType::kSightings},
                         {"uniform", InjectionType::kUniform}},
                        "injected poses: consistent with a sighting, or uniform over free space");
  t.Double("injection_bearing_sigma_rad",
           [](P& p) -> double& { return p.recovery.injection_bearing_sigma_rad; }, 0, 10, "rad",
           "spread of sighting-based poses about the beacon");
  t.Bool("adaptive", [](P& p) -> bool& { return p.adaptive.enabled; },
         "KLD-sampling (Fox 2003); particles is the maximum");
  t.Double("kld_epsilon", [](P& p) -> double& { return p.adaptive.epsilon; }, 1e-4, 1, "",
           "KLD bound");
  t.Double("kld_z", [](P& p) -> double& { return p.adaptive.z_quantile; }, 0, 10, "",
           "KLD normal quantile");
  t.Int<int>("min_particles", [](P& p) -> int& { return p.adaptive.min_particles; }, 1,
             kMaxParticles, "", "KLD lower bound (<= particles)");
  t.Double("kld_bin_m", [](P& p) -> double& { return p.adaptive.bin_xy_m; }, 1e-3, 100, "m",
           "KLD histogram bin, x and y");
  t.Double("kld_bin_rad", [](P& p) -> double& { return p.adaptive.bin_heading_rad; }, 1e-3, 10,
           "rad", "KLD histogram bin, heading");
  return t;
}

BoundTable<PlanarEkfParams> EkfTable() {
  using P = PlanarEkfParams;
  BoundTable<P> t;
  AddMotion<P>(t, [](P& p) -> MotionModelParams& { return p.motion; }, false);
  AddSensor<P>(t, [](P& p) -> BeaconSensorParams& { return p.sensor; }, false);
  t.Double("gate_nis", [](P& p) -> double& { return p.gate_nis; }, 0, 1e9, "",
           "chi-square gate per sighting (2 dof: 13.8 is 99.9%)");
  t.Int<int>("reacquire_after", [](P& p) -> int& { return p.reacquire_after; }, 0, 1000000, "",
             "gated-out sightings in a row after which P is inflated at each further one, "
             "until one passes (0: never)");
  t.Double("reacquire_inflation", [](P& p) -> double& { return p.reacquire_inflation; }, 1, 1e6,
           "", "factor on P per further gated-out sighting (reacquire_after)");
  t.Bool("fitted_noise", [](P& p) -> bool& { return p.fitted_noise; },
         "on a source that fits its noise (MRCLAM): sensor sigmas and biases and the velocity "
         "odometry's fields from the fit");
  t.Double("fitted_sensor_scale", [](P& p) -> double& { return p.fitted_sensor_scale; }, 0.01, 100,
           "", "fitted_noise: factor on the fitted sensor sigmas");
  t.Double("fitted_motion_scale", [](P& p) -> double& { return p.fitted_motion_scale; }, 0.01,
           1e4, "", "fitted_noise: factor on the fitted odometry noise variances");
  t.Bool("fitted_correlation", [](P& p) -> bool& { return p.fitted_correlation; },
         "fitted_noise: weigh repeated sightings of a landmark by the fitted serial correlation "
         "of its errors (variance times 1 + 2 f q / (1 - q)); false: as independent");
  t.Bool("fitted_turn_noise", [](P& p) -> bool& { return p.fitted_turn_noise; },
         "fitted_noise: the turn noise per second plus per radian turned, fitted jointly; false: "
         "per second only");
  t.Enum<CorrelationModel>(
      "correlation_model", [](P& p) -> CorrelationModel& { return p.correlation_model; },
      {{"discount", CorrelationModel::kDiscount}, {"state", CorrelationModel::kState}},
      "fitted_correlation: discount (variance times that factor) or state (each landmark's "
      "correlated range and bearing error as an AR(1) in the filter state)");
  t.Bool("heading_drift_state", [](P& p) -> bool& { return p.heading_drift_state; },
         "fitted_noise, velocity odometry: estimate a slowly varying heading-rate bias as state "
         "(an AR(1) with the fit's slow turn error); false: white turn noise only");
  t.Bool("camera_range_state", [](P& p) -> bool& { return p.camera_range_state; },
         "fitted_noise, range-bearing sightings: estimate the camera's range offset and scale as "
         "state (prior: the fit robots' robot-to-robot spread); false: the fit's pooled bias only");
  t.Double("camera_time_s", [](P& p) -> double& { return p.camera_time_s; }, 0, 1e6, "s",
           "camera_range_state: time constant of the offset and scale (0: constant)");
  t.Double("camera_prior_scale", [](P& p) -> double& { return p.camera_prior_scale; }, 0, 100, "",
           "camera_range_state: factor on the fitted robot-to-robot spread (the prior's sigma)");
  t.Bool("odometry_state", [](P& p) -> bool& { return p.odometry_state; },
         "fitted_noise, velocity odometry: estimate v_scale, w_scale and turn_per_m as state "
         "(self-calibration; prior: the fit robots' robot-to-robot spread)");
  t.Double("odometry_state_time_s", [](P& p) -> double& { return p.odometry_state_time_s; }, 0,
           1e6, "s", "odometry_state: time constant of the three states (0: constant)");
  t.Double("odometry_prior_scale", [](P& p) -> double& { return p.odometry_prior_scale; }, 0, 100,
           "", "odometry_state: factor on the fitted robot-to-robot spread");
  t.Fixed("init.type", "pose", "around the first reference pose (the only init)");
  t.DoubleArray<3>("init.sigma", [](P& p) -> std::array<double, 3>& { return p.init_sigma; }, 0,
                   100, "m, m, rad", "initial belief sigma (x, y, heading)");
  return t;
}

Expected<ParticleFilterParams> ReadParticleFilter(const nlohmann::json& filter) {
  ParticleFilterParams p;
  FieldReader r(filter, "/filter");
  r.Accept("type");
  ParticleTable().ReadInto(r, &p);
  const RecoveryParams& rec = p.recovery;
  const KldParams& k = p.adaptive;
  if (!r.failed() && rec.alpha_slow >= rec.alpha_fast && rec.type == RecoveryType::kAugmented)
    r.Fail("alpha_slow", "alpha_slow = " + Num(rec.alpha_slow) + " must be < alpha_fast = " +
                             Num(rec.alpha_fast) + " (augmented MCL, Thrun Table 8.3)");
  if (!r.failed() && k.enabled && k.min_particles > p.particles)
    r.Fail("min_particles", "min_particles = " + std::to_string(k.min_particles) +
                                " must be <= particles = " + std::to_string(p.particles));
  if (auto err = r.Finish()) return *err;
  if (!(p.laser.z_hit + p.laser.z_rand > 0.0))
    return InputError{"/filter/laser/z_rand", "laser.z_hit + laser.z_rand = 0; the likelihood "
                                              "field's mixture needs a weight > 0"};
  return p;
}

// The likelihood field of a laser particle filter (null for beacons only), from the source's
// laser and distance field; an error at /filter/sensors when the source has no laser.
Expected<std::shared_ptr<const LikelihoodField>> LaserFieldFor(const PlanarSource& source,
                                                               const ParticleFilterParams& p) {
  if (p.sensors == PlanarSensors::kBeacons) return std::shared_ptr<const LikelihoodField>();
  if (source.laser() == nullptr || source.distance_field() == nullptr)
    return InputError{"/filter/sensors",
                      std::string("sensors \"") + (p.sensors == PlanarSensors::kLaser ? "laser" : "both") +
                          "\" weighs laser scans; the scenario's source has no \"laser\" (a "
                          "simulated source with \"map\" and \"laser\": {...}, e.g. the bundled "
                          "lab-laser)"};
  return std::make_shared<const LikelihoodField>(source.distance_field(), p.laser,
                                                 source.laser()->params().max_range_m);
}

Expected<PlanarEkfParams> ReadEkf(const nlohmann::json& filter) {
  PlanarEkfParams p;
  if (auto err = EkfTable().Read(filter, "/filter", &p)) return *err;
  return p;
}

}  // namespace

std::vector<FilterInfo> PlanarFilterInfos() {
  return {
      FilterInfo{"planar", "particle",
                 "Monte Carlo localisation against the beacon map (Thrun et al. 2005, ch. 8)",
                 ParticleTable().Describe(ParticleFilterParams{}), "built-in", nullptr, {}},
      FilterInfo{"planar", "ekf", "EKF localisation with known beacon identities",
                 EkfTable().Describe(PlanarEkfParams{}), "built-in", nullptr, {}},
      GridMappingFilterInfo(),
      RbpfSlamFilterInfo(),
  };
}

Expected<TrialRunnerPtr> BuildPlanarPoint(const nlohmann::json& scenario,
                                          const nlohmann::json& filter, const BuildContext& ctx) {
  const FilterRegistry own = ctx.filters ? FilterRegistry() : RegistryOf(PlanarFilterInfos());
  auto info = ResolveFilterType(filter, "planar", ctx.filters ? *ctx.filters : own);
  if (!info) return info.error();
  const std::string& type = (*info)->type;
  // Parse the filter before loading data, so a bad filter fails fast.
  if (type == "particle") {
    auto params = ReadParticleFilter(filter);
    if (!params) return params.error();
    auto source = BuildPlanarSource(scenario, ctx);
    if (!source) return source.error();
    auto field = LaserFieldFor(**source, *params);
    if (!field) return field.error();
    return MakePlanarParticleTrialRunner(*source, *params, *field);
  }
  if (type == "ekf") {
    auto params = ReadEkf(filter);
    if (!params) return params.error();
    auto source = BuildPlanarSource(scenario, ctx);
    if (!source) return source.error();
    return MakePlanarEkfTrialRunner(*source, *params);
  }
  if (type == "grid-mapping") return BuildGridMappingPoint(scenario, filter, ctx);
  if (type == "rbpf-slam") return BuildRbpfSlamPoint(scenario, filter, ctx);
  const auto* make = std::any_cast<PlanarEstimatorMaker>(&(*info)->make_estimator);
  if (make == nullptr)
    return InputError{"/filter/type", "filter type \"" + type + "\" has no planar estimator"};
  std::vector<double> values;
  FieldReader r(filter, "/filter");
  r.Accept("type");
  ReadPluginParams(r, (*info)->params, &values);
  if (auto err = r.Finish()) return *err;
  auto source = BuildPlanarSource(scenario, ctx);
  if (!source) return source.error();
  // A plugin gets the laser's scans whenever the source simulates a laser (plugin ABI v2).
  const bool scans = (*source)->laser() != nullptr;
  return MakePlanarTrialRunner(*source, (*make)(std::move(values)), 1, scans);
}

}  // namespace mcb
