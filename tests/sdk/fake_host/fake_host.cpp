// fake_host PLUGIN.so rail|planar|abi: loads a plugin through the C ABI and checks it.
//   rail:   rail-alpha-beta on a synthetic sonar (h(x) = x, sigma 0.02 m) at constant speed
//   planar: planar-ukf on a circle among 8 beacons, noisy odometry poses and range-bearing
//   abi:    a host of another ABI version is refused with a message naming both versions
// Checks: every step succeeds with a finite, symmetric belief; RMSE and mean NEES within loose
// bounds. Exit 0 on success, 1 with a message otherwise.
#include <dlfcn.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "mcbench/estimator_plugin.h"

struct mcb_rng {
  std::mt19937_64 engine;
};
struct mcb_registrar {
  std::vector<mcb_estimator_def> defs;
};

namespace {

constexpr double kPi = 3.14159265358979323846;
double Wrap(double a) { return std::remainder(a, 2.0 * kPi); }

int Fail(const std::string& message) {
  std::fprintf(stderr, "fake_host: %s\n", message.c_str());
  return 1;
}

mcb_status Register(mcb_registrar* r, const mcb_estimator_def* def, mcb_error*) {
  r->defs.push_back(*def);
  return MCB_OK;
}
uint64_t NextU64(mcb_rng* r) { return r->engine(); }
double Uniform(mcb_rng* r) { return std::uniform_real_distribution<double>(0, 1)(r->engine); }
double Normal(mcb_rng* r) { return std::normal_distribution<double>()(r->engine); }
void FillNormal(mcb_rng* r, double* out, size_t n) {
  for (size_t i = 0; i < n; ++i) out[i] = Normal(r);
}
mcb_status SensorEval(const void*, int32_t sensor, double x, double* h, double* dh, double* sigma) {
  if (sensor != 0) return MCB_ERROR;
  *h = x;
  *dh = 1.0;
  *sigma = 0.02;
  return MCB_OK;
}

mcb_host_api MakeHost() {
  mcb_host_api host{};
  host.abi_version = MCB_PLUGIN_ABI_VERSION;
  host.struct_size = sizeof(mcb_host_api);
  host.register_estimator = &Register;
  host.next_u64 = &NextU64;
  host.uniform = &Uniform;
  host.normal = &Normal;
  host.fill_normal = &FillNormal;
  host.rail_sensor_eval = &SensorEval;
  return host;
}

mcb_belief BlankBelief() {
  mcb_belief b{};
  b.measurements_used = b.measurements_rejected = -1;
  b.nis = b.ess = NAN;
  return b;
}

bool GoodBelief(const mcb_belief& b, int dim) {
  for (int i = 0; i < dim; ++i) {
    if (!std::isfinite(b.mean[i])) return false;
    for (int j = 0; j < dim; ++j) {
      if (!std::isfinite(b.covariance[i * 3 + j])) return false;
      if (b.covariance[i * 3 + j] != b.covariance[j * 3 + i]) return false;
    }
    if (!(b.covariance[i * 3 + i] > 0.0)) return false;
  }
  return true;
}

// Runs `steps` steps; step_fn fills the step and returns the truth; returns 0 or a failure.
struct Score {
  double sq_error = 0, nees = 0;
  int n = 0;
};

int RunRail(const mcb_host_api& host, const mcb_estimator_def& def) {
  mcb_rail_scenario scenario{};
  for (auto& s : scenario.sensors) s = {0, 0.0, 0.0, 0.0, 0.0};
  scenario.sensors[0] = {1, 0.1, 3.0, 0.0, 0.0};
  scenario.motion_gain = 1.0;
  scenario.motion_q_m2_per_s = 1e-4;
  scenario.init_x_m = 0.2;
  scenario.init_sigma_m = 0.05;
  scenario.wall_x_m = 0.0;  // the rail: wall stop and far end
  scenario.end_x_m = 3.2;
  std::vector<double> params;
  for (uint32_t i = 0; i < def.param_count; ++i) params.push_back(def.params[i].default_value);
  mcb_rng rng{std::mt19937_64(1)}, init_rng{std::mt19937_64(2)}, world{std::mt19937_64(3)};
  mcb_create_args args{&host,           &rng,      &init_rng, params.data(),
                       def.param_count, &scenario, nullptr,   0};
  void* state = nullptr;
  mcb_error err{};
  if (def.create(&args, &state, &err) != MCB_OK) return Fail(std::string("create: ") + err.message);
  Score score;
  double x = 0.2;
  std::normal_distribution<double> noise(0.0, 0.02);
  for (uint64_t k = 0; k < 400; ++k) {
    mcb_rail_step step{};
    step.index = k;
    step.dt_s = k == 0 ? 0.0 : 0.02;
    step.time_s = 0.02 * static_cast<double>(k);
    step.v_cmd_mps = step.model_speed_mps = 0.25;
    x += 0.25 * step.dt_s;
    for (double& r : step.readings) r = NAN;
    step.readings[0] = k % 50 == 7 ? 9.0 : x + noise(world.engine);  // an outlier now and then
    mcb_belief b = BlankBelief();
    if (def.step(state, &step, &b, &err) != MCB_OK)
      return Fail(std::string("step: ") + err.message);
    if (!GoodBelief(b, 1))
      return Fail("rail belief not finite/positive at step " + std::to_string(k));
    const double e = b.mean[0] - x;
    score.sq_error += e * e;
    score.nees += e * e / b.covariance[0];
    ++score.n;
  }
  def.destroy(state);
  const double rmse = std::sqrt(score.sq_error / score.n), nees = score.nees / score.n;
  std::printf("rail-alpha-beta: RMSE %.4f m, mean NEES %.2f\n", rmse, nees);
  if (!(rmse < 0.03)) return Fail("rail RMSE too large");
  if (!(nees > 0.1 && nees < 5.0)) return Fail("rail NEES far from 1");

  // A sensor the models cannot evaluate fails create() with a message, not a crash.
  params[0] = 1.0;
  if (def.create(&args, &state, &err) == MCB_OK)
    return Fail("create with an unusable sensor succeeded");
  std::printf("unusable sensor refused: %s\n", err.message);
  return 0;
}

int RunPlanar(const mcb_host_api& host, const mcb_estimator_def& def) {
  std::vector<mcb_beacon> beacons;
  for (int i = 0; i < 8; ++i) {
    mcb_beacon b{};
    b.id = 10 + i;
    b.x_m = 4.0 * std::cos(i * kPi / 4);
    b.y_m = 4.0 * std::sin(i * kPi / 4);
    b.covariance[0] = b.covariance[4] = 1e-4;
    beacons.push_back(b);
  }
  mcb_planar_scenario scenario{};
  scenario.beacons = beacons.data();
  scenario.beacon_count = static_cast<uint32_t>(beacons.size());
  scenario.camera_x_m = 0.1;
  const double r0 = 2.0;
  scenario.init_pose[0] = r0;
  scenario.init_pose[2] = kPi / 2;
  scenario.init_sigma[0] = scenario.init_sigma[1] = 0.1;
  scenario.init_sigma[2] = 0.05;
  std::vector<double> params;
  for (uint32_t i = 0; i < def.param_count; ++i) {  // defaults, the simulated sensor's sigmas
    const std::string name = def.params[i].name;
    const bool sigma = name == "range_sigma_m" || name == "bearing_sigma_rad";
    params.push_back(sigma ? 0.05 : def.params[i].default_value);
  }
  mcb_rng rng{std::mt19937_64(1)}, init_rng{std::mt19937_64(2)}, world{std::mt19937_64(3)};
  mcb_create_args args{&host,           &rng,    &init_rng, params.data(),
                       def.param_count, nullptr, &scenario, 0};
  void* state = nullptr;
  mcb_error err{};
  if (def.create(&args, &state, &err) != MCB_OK) return Fail(std::string("create: ") + err.message);
  std::normal_distribution<double> n1(0.0, 1.0);
  double odom[3] = {r0, 0.0, kPi / 2};
  double truth[3] = {r0, 0.0, kPi / 2};
  Score score;
  int used = 0;
  for (uint64_t k = 0; k < 600; ++k) {
    const double dt = k == 0 ? 0.0 : 0.1;
    const double v = 0.2, w = v / r0;
    if (k > 0) {  // truth moves; odometry integrates a noisy copy of the motion
      const double h1 = truth[2] + 0.5 * w * dt;
      truth[0] += v * dt * std::cos(h1);
      truth[1] += v * dt * std::sin(h1);
      truth[2] = Wrap(truth[2] + w * dt);
      const double vn = v * (1 + 0.03 * n1(world.engine)), wn = w + 0.01 * n1(world.engine);
      const double o1 = odom[2] + 0.5 * wn * dt;
      odom[0] += vn * dt * std::cos(o1);
      odom[1] += vn * dt * std::sin(o1);
      odom[2] = Wrap(odom[2] + wn * dt);
    }
    std::vector<mcb_planar_sighting> sightings;
    const double cx = truth[0] + 0.1 * std::cos(truth[2]), cy = truth[1] + 0.1 * std::sin(truth[2]);
    for (const mcb_beacon& b : beacons) {
      const double range = std::hypot(b.x_m - cx, b.y_m - cy);
      const double bearing = Wrap(std::atan2(b.y_m - cy, b.x_m - cx) - truth[2]);
      if (std::fabs(bearing) > 0.6 || k % 3 != 0) continue;
      mcb_planar_sighting s{};
      s.beacon_id = b.id;
      s.kind = MCB_SIGHTING_RANGE_BEARING;
      s.x_m = s.y_m = s.heading_rad = NAN;
      const double g = std::fmax(range, 1.0);
      s.range_m = range + 0.05 * g * n1(world.engine);
      s.bearing_rad = Wrap(bearing + 0.05 * g * n1(world.engine));
      sightings.push_back(s);
    }
    mcb_planar_sighting unknown{};
    unknown.beacon_id = 999;
    unknown.range_m = 1.0;
    sightings.push_back(unknown);  // an unknown id: rejected, never used
    mcb_planar_step step{};
    step.index = k;
    step.dt_s = dt;
    step.time_s = 0.1 * static_cast<double>(k);
    step.odometry_kind = MCB_ODOMETRY_POSE;
    step.odom_x_m = odom[0];
    step.odom_y_m = odom[1];
    step.odom_heading_rad = odom[2];
    step.odom_v_mps = step.odom_w_radps = NAN;
    step.sightings = sightings.data();
    step.sighting_count = static_cast<uint32_t>(sightings.size());
    mcb_belief b = BlankBelief();
    if (def.step(state, &step, &b, &err) != MCB_OK)
      return Fail(std::string("step: ") + err.message);
    if (!GoodBelief(b, 3))
      return Fail("planar belief not finite/positive at step " + std::to_string(k));
    if (b.measurements_rejected < 1) return Fail("the unknown beacon id was not rejected");
    used += b.measurements_used;
    const double e[2] = {b.mean[0] - truth[0], b.mean[1] - truth[1]};
    const double* P = b.covariance;
    const double det = P[0] * P[4] - P[1] * P[3];
    score.sq_error += e[0] * e[0] + e[1] * e[1];
    score.nees += (P[4] * e[0] * e[0] - 2 * P[1] * e[0] * e[1] + P[0] * e[1] * e[1]) / det / 2.0;
    ++score.n;
  }
  def.destroy(state);
  const double rmse = std::sqrt(score.sq_error / score.n), nees = score.nees / score.n;
  std::printf("planar-ukf: RMSE %.3f m, mean NEES (x, y; per dof) %.2f, sightings used %d\n", rmse,
              nees, used);
  if (!(rmse < 0.15)) return Fail("planar RMSE too large");
  if (!(nees > 0.1 && nees < 5.0)) return Fail("planar NEES far from 1");
  if (used < 100) return Fail("too few sightings used");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) return Fail("usage: fake_host PLUGIN.so rail|planar|abi");
  void* lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  if (lib == nullptr) return Fail(std::string("dlopen: ") + dlerror());
  void* sym = dlsym(lib, MCB_PLUGIN_ENTRY_NAME);
  if (sym == nullptr) return Fail("no entry point");
  mcb_plugin_init_fn init;
  std::memcpy(&init, &sym, sizeof(init));
  mcb_host_api host = MakeHost();
  const std::string mode = argv[2];
  mcb_registrar registrar;
  uint32_t abi = 0;
  mcb_error err{};
  if (mode == "abi") {
    host.abi_version = MCB_PLUGIN_ABI_VERSION + 1;
    if (init(&host, &registrar, &abi, &err) == MCB_OK)
      return Fail("a host of another ABI was accepted");
    if (abi != MCB_PLUGIN_ABI_VERSION) return Fail("plugin_abi_version not set");
    std::printf("refused: %s\n", err.message);
    return std::strstr(err.message, "version") != nullptr ? 0 : Fail("message names no version");
  }
  if (init(&host, &registrar, &abi, &err) != MCB_OK)
    return Fail(std::string("init: ") + err.message);
  if (registrar.defs.size() != 1) return Fail("expected one estimator");
  const mcb_estimator_def& def = registrar.defs[0];
  std::printf("registered %s (%u parameters)\n", def.type_name, def.param_count);
  if (mode == "rail" && def.robot == MCB_ROBOT_RAIL) return RunRail(host, def);
  if (mode == "planar" && def.robot == MCB_ROBOT_PLANAR) return RunPlanar(host, def);
  return Fail("mode and robot do not match");
}
