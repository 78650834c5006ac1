// {"robot": "planar", "source": {...}, "events": [...]} -> PlanarSource. Field list and defaults:
// see the report in issue 3 and the comments below; every key is validated with FieldReader.
// "format": "enmt482" (default: run/path + beacons, below) or "mrclam" (dataset + subject:
// mrclam_source_builder.h). A simulated source may add "laser": {...} (needs "map"; fields and
// defaults: laser_simulator.h, read by laser_source.h) and "speed" (default 1, 0.05..20: the
// path driven that many times faster, laser_source.h).
#include "robots/planar/planar_source_builder.h"

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "mcb/core/file_error.h"
#include "mcb/robots/planar/occupancy_grid_reader.h"
#include "mcb/robots/planar/beacon_map_reader.h"
#include "mcb/robots/planar/occupancy_grid.h"
#include "mcb/robots/planar/planar_log_reader.h"
#include "mcb/robots/planar/camera_offset.h"
#include "mcb/robots/planar/grid_alignment_cache.h"
#include "mcb/robots/planar/grid_alignment.h"
#include "mcb/robots/planar/laser_simulator.h"
#include "mcb/robots/planar/likelihood_field.h"
#include "mcb/robots/planar/planar_noise_fit.h"
#include "robots/planar/mrclam_source_builder.h"
#include "robots/planar/laser_source.h"
#include "robots/planar/planar_sources.h"
#include "core/field_reader.h"
#include "mcb/core/nan.h"

namespace mcb {
namespace {


// What a recorded run yields once per job: the camera offset and the noise model.
struct PlanarRunFit {
  CameraOffsetFit camera;
  PlanarNoiseFit noise;
};

// Resolves `rel` under the data root (error at `pointer`), checks the manifest, and reads the
// file once per job through the cache.
template <class T, class Read>
Expected<std::shared_ptr<const T>> LoadCached(const BuildContext& ctx, const std::string& rel,
                                              const std::string& pointer, const std::string& kind,
                                              Read read, std::string* resolved = nullptr) {
  auto file = ctx.data.ResolveFile(rel, pointer);
  if (!file) return file.error();
  if (auto err = ctx.data.VerifyAgainstManifest(*file)) return *err;
  if (resolved != nullptr) *resolved = file->string();
  return ctx.cache.GetOrBuild<T>(kind + "|" + file->string(),
                                 [&]() -> Expected<std::shared_ptr<const T>> {
                                   auto v = read(*file, rel);
                                   if (!v) return AtFieldNamingFile(v.error(), pointer);
                                   return std::make_shared<const T>(std::move(*v));
                                 });
}

struct EventSpec {
  PlanarEvent event;
  std::string pointer;  // of the event object
};

struct SimOverrides {
  double range_sigma_m = kNaN, range_sigma_per_m = kNaN;
  double bearing_sigma_rad = kNaN, bearing_sigma_per_m = kNaN;
  double orientation_sigma_rad = kNaN, orientation_sigma_per_m = kNaN;
  double sensor_noise_scale = 1.0, odometry_noise_scale = 1.0;
  bool odometry_bias = true;
  double detection_rate = kNaN, fov_rad = kNaN, range_min_m = kNaN, range_max_m = kNaN;
  double outlier_rate = kNaN;
};

void ReadOverrides(FieldReader& s, SimOverrides* o) {
  constexpr double kBig = 1e3;
  s.Double("range_sigma_m", &o->range_sigma_m, 0.0, kBig);
  s.Double("range_sigma_per_m", &o->range_sigma_per_m, 0.0, kBig);
  s.Double("bearing_sigma_rad", &o->bearing_sigma_rad, 0.0, 3.0);
  s.Double("bearing_sigma_per_m", &o->bearing_sigma_per_m, 0.0, 3.0);
  s.Double("orientation_sigma_rad", &o->orientation_sigma_rad, 0.0, 3.0);
  s.Double("orientation_sigma_per_m", &o->orientation_sigma_per_m, 0.0, 3.0);
  s.Double("sensor_noise_scale", &o->sensor_noise_scale, 0.0, 100.0);
  s.Double("odometry_noise_scale", &o->odometry_noise_scale, 0.0, 100.0);
  s.Bool("odometry_bias", &o->odometry_bias);
  s.Double("detection_rate", &o->detection_rate, 0.0, 1.0);
  s.Double("fov_rad", &o->fov_rad, 0.0, 6.283185307179586);
  s.Double("range_min_m", &o->range_min_m, 0.0, kBig);
  s.Double("range_max_m", &o->range_max_m, 0.0, kBig);
  s.Double("outlier_rate", &o->outlier_rate, 0.0, 1.0);
  if (!std::isnan(o->range_min_m) && !std::isnan(o->range_max_m) &&
      !(o->range_min_m < o->range_max_m)) {
    s.Fail("range_max_m", "range_max_m = " + Num(o->range_max_m) +
                              "; must be > range_min_m = " + Num(o->range_min_m));
  }
}

PlanarNoiseModel ApplyOverrides(PlanarNoiseModel m, const SimOverrides& o) {
  // A sigma given alone is constant over range; with its *_per_m it is a + b r.
  auto set = [](LinearSigma* s, double a, double b) {
    if (!std::isnan(a)) *s = {a, std::isnan(b) ? 0.0 : b};
    else if (!std::isnan(b)) s->b = b;
  };
  set(&m.range_sigma, o.range_sigma_m, o.range_sigma_per_m);
  set(&m.bearing_sigma, o.bearing_sigma_rad, o.bearing_sigma_per_m);
  set(&m.orientation_sigma, o.orientation_sigma_rad, o.orientation_sigma_per_m);
  for (LinearSigma* s : {&m.range_sigma, &m.bearing_sigma, &m.orientation_sigma}) {
    s->a *= o.sensor_noise_scale;
    s->b *= o.sensor_noise_scale;
  }
  const double var_scale = o.odometry_noise_scale * o.odometry_noise_scale;
  m.alpha1 *= var_scale;
  m.alpha2 *= var_scale;
  m.alpha3 *= var_scale;
  m.alpha4 *= var_scale;
  if (!o.odometry_bias) m.translation_bias = m.rotation_bias = 0.0;
  if (!std::isnan(o.detection_rate))
    for (double& r : m.detection_rate) r = o.detection_rate;
  if (!std::isnan(o.fov_rad)) {
    m.bearing_min_rad = -0.5 * o.fov_rad;
    m.bearing_max_rad = 0.5 * o.fov_rad;
  }
  if (!std::isnan(o.range_min_m)) m.range_min_m = o.range_min_m;
  if (!std::isnan(o.range_max_m)) m.range_max_m = o.range_max_m;
  if (!std::isnan(o.outlier_rate)) m.outlier_rate = o.outlier_rate;
  return m;
}

std::optional<InputError> ReadEvents(const nlohmann::json& events, std::vector<EventSpec>* out) {
  if (!events.is_array())
    return InputError{"/scenario/events", "expected an array of events, got " + JsonTypeName(events)};
  for (std::size_t i = 0; i < events.size(); ++i) {
    EventSpec e;
    e.pointer = "/scenario/events/" + std::to_string(i);
    FieldReader r(events[i], e.pointer);
    r.Enum("type", &e.event.type,
           {{"kidnap", PlanarEvent::Type::kKidnap},
            {"odometry_jump", PlanarEvent::Type::kOdometryJump}},
           /*required=*/true);
    std::int64_t step = 0;
    r.Int("step", &step, 0, std::numeric_limits<std::int32_t>::max(), /*required=*/true);
    e.event.step = static_cast<std::uint64_t>(step);
    r.Double("dx_m", &e.event.dx_m, -1e3, 1e3);
    r.Double("dy_m", &e.event.dy_m, -1e3, 1e3);
    r.Double("dheading_rad", &e.event.dheading_rad, -10.0, 10.0);
    if (e.event.type == PlanarEvent::Type::kKidnap)
      r.Int("to_step", &e.event.to_step, 0, std::numeric_limits<std::int32_t>::max());
    if (auto err = r.Finish()) return err;
    out->push_back(e);
  }
  return std::nullopt;
}

}  // namespace

Expected<std::shared_ptr<const PlanarSource>> BuildPlanarSource(const nlohmann::json& scenario,
                                                                const BuildContext& ctx) {
  FieldReader r(scenario, "/scenario");
  std::string robot;
  r.String("robot", &robot, /*required=*/true);
  if (!r.failed() && robot != "planar")
    r.Fail("robot", "robot \"" + robot + "\" given to the planar source builder; expected \"planar\"");
  r.Accept("source");
  r.Accept("events");
  if (!r.failed() && r.Raw("source") == nullptr) r.Fail("source", "required field is missing");
  if (auto err = r.Finish()) return *err;
  if (IsMrclamScenario(scenario)) return BuildMrclamSource(scenario, ctx);

  enum class Type { kRecorded, kSimulated };
  Type type = Type::kRecorded;
  std::string run_rel, beacons_rel, map_rel;
  std::vector<double> camera;
  double keep_sightings = 1.0;
  SimOverrides overrides;
  FieldReader s(*r.Raw("source"), "/scenario/source");
  s.Enum("type", &type, {{"recorded", Type::kRecorded}, {"simulated", Type::kSimulated}},
         /*required=*/true);
  std::string format = "enmt482";
  s.String("format", &format);
  if (!s.failed() && format != "enmt482")
    s.Fail("format", "unknown format \"" + format + "\"; expected \"enmt482\" or \"mrclam\"");
  const std::string run_key = type == Type::kRecorded ? "run" : "path";
  s.String(run_key, &run_rel, /*required=*/true);
  s.String("beacons", &beacons_rel, /*required=*/true);
  s.String("map", &map_rel);
  s.DoubleList("camera", &camera, 3, -10.0, 10.0);
  std::vector<double> map_pose;
  s.DoubleList("map_pose", &map_pose, 3, -1e4, 1e4);
  if (!map_pose.empty() && map_rel.empty())
    s.Fail("map_pose", "map_pose places the occupancy grid; it needs \"map\"");
  if (type == Type::kRecorded) {
    s.Double("keep_sightings", &keep_sightings, 0.0, 1.0);
  } else {
    ReadOverrides(s, &overrides);
  }
  // The laser and the speed factor (laser_source.h): simulated sources only.
  const nlohmann::json* laser_json = nullptr;
  double speed = 1.0;
  LaserParams laser_params;
  if (type == Type::kSimulated) {
    s.Accept("laser");
    laser_json = s.Raw("laser");
    s.Double("speed", &speed, 0.05, 20.0);
    if (laser_json != nullptr && !s.failed() && map_rel.empty())
      s.Fail("laser", "the laser is simulated in the occupancy grid; it needs \"map\"");
  }
  if (auto err = s.Finish()) return *err;
  if (laser_json != nullptr)
    if (auto err = ReadLaserParams(*laser_json, "/scenario/source/laser", &laser_params)) return *err;

  std::vector<EventSpec> events;
  if (const nlohmann::json* ev = r.Raw("events"); ev != nullptr)
    if (auto err = ReadEvents(*ev, &events)) return *err;

  // Load (once per job) and fit.
  std::string run_file, beacons_file;
  auto run = LoadCached<PlanarRun>(ctx, run_rel, "/scenario/source/" + run_key, "planar-run",
                                   [](const std::filesystem::path& f, const std::string& name) {
                                     return ReadPlanarLog(f, name);
                                   }, &run_file);
  if (!run) return run.error();
  auto beacons = LoadCached<BeaconMap>(ctx, beacons_rel, "/scenario/source/beacons", "beacon-map",
                                       [](const std::filesystem::path& f, const std::string& name) {
                                         return ReadBeaconMap(f, name);
                                       }, &beacons_file);
  if (!beacons) return beacons.error();
  std::shared_ptr<const OccupancyGrid> grid;
  std::string grid_key;  // the placed grid's cache key
  if (!map_rel.empty()) {
    std::string grid_file;
    auto g = LoadCached<OccupancyGrid>(ctx, map_rel, "/scenario/source/map", "occupancy-grid",
                                       [&ctx](const std::filesystem::path& f, const std::string& name) {
                                         return ReadOccupancyGrid(f, name, ctx.data);
                                       }, &grid_file);
    if (!g) return g.error();
    // The lab map is not in the beacon map's frame: place it under the run's reference path
    // (once per input: in the on-disk cache, robots/planar/grid_alignment_cache.h), unless the spec
    // says where it is.
    std::string key = "occupancy-grid-placed|" + grid_file + "|";
    key += map_pose.empty() ? "aligned-to|" + run_file
                            : Num(map_pose[0]) + "," + Num(map_pose[1]) + "," + Num(map_pose[2]);
    auto placed = ctx.cache.GetOrBuild<OccupancyGrid>(
        key, [&]() -> Expected<std::shared_ptr<const OccupancyGrid>> {
          const Pose2 pose = map_pose.empty() ? CachedAlignGridToPath(**g, **run, ctx.cache.disk()).grid_in_map
                                              : Pose2{map_pose[0], map_pose[1], WrapAngle(map_pose[2])};
          return std::make_shared<const OccupancyGrid>((*g)->Placed(pose));
        });
    if (!placed) return placed.error();
    grid = *placed;
    grid_key = key;
  }
  const std::size_t steps = (*run)->steps.size();
  for (const auto& e : events) {
    if (e.event.step >= steps) {
      return InputError{e.pointer + "/step", "step = " + std::to_string(e.event.step) +
                                                 "; the run has " + std::to_string(steps) +
                                                 " steps (0.." + std::to_string(steps - 1) + ")"};
    }
    if (e.event.to_step >= static_cast<std::int64_t>(steps)) {
      return InputError{e.pointer + "/to_step", "to_step = " + std::to_string(e.event.to_step) +
                                                    "; the run has " + std::to_string(steps) + " steps"};
    }
    if (type == Type::kRecorded && e.event.type == PlanarEvent::Type::kKidnap) {
      return InputError{e.pointer + "/type", "a kidnap moves the truth, which a recorded run "
                                             "cannot do; use a simulated source or an "
                                             "\"odometry_jump\""};
    }
  }
  auto fit = ctx.cache.GetOrBuild<PlanarRunFit>(
      "planar-fit|" + run_file + "|" + beacons_file,
      [&]() -> Expected<std::shared_ptr<const PlanarRunFit>> {
        auto f = std::make_shared<PlanarRunFit>();
        f->camera = EstimateCameraOffset(**run, **beacons);
        if (f->camera.sightings_used < 10) {
          return InputError{"/scenario/source/beacons",
                            "only " + std::to_string(f->camera.sightings_used) +
                                " sightings of the run match beacons of the map (need >= 10 to "
                                "estimate the camera offset); do the run and the map belong together?"};
        }
        f->noise = FitPlanarNoise(**run, **beacons, f->camera.camera_in_base);
        return std::shared_ptr<const PlanarRunFit>(std::move(f));
      });
  if (!fit) return fit.error();
  const Pose2 camera_in_base = camera.empty() ? (*fit)->camera.camera_in_base
                                              : Pose2{camera[0], camera[1], WrapAngle(camera[2])};
  std::vector<PlanarEvent> plain;
  for (const auto& e : events) plain.push_back(e.event);
  if (type == Type::kRecorded) {
    return MakeRecordedPlanarSource(*run, *beacons, grid, camera_in_base,
                                    RecordedVariant{keep_sightings, std::move(plain)});
  }
  auto sim = std::make_shared<const PlanarSimulator>(
      **run, **beacons, ApplyOverrides((*fit)->noise.model, overrides), camera_in_base,
      std::move(plain));
  auto simulated = MakeSimulatedPlanarSource(std::move(sim), *beacons, grid);
  if (laser_json == nullptr && speed == 1.0) return simulated;
  std::shared_ptr<const LaserSimulator> laser;
  std::shared_ptr<const DistanceField> distance_field;
  if (laser_json != nullptr) {
    laser = std::make_shared<const LaserSimulator>(grid, laser_params);
    auto field = ctx.cache.GetOrBuild<DistanceField>(
        "distance-field|" + grid_key, [&]() -> Expected<std::shared_ptr<const DistanceField>> {
          return std::make_shared<const DistanceField>(*grid);
        });
    if (!field) return field.error();
    distance_field = *field;
  }
  return MakeLaserPlanarSource(std::move(simulated), std::move(laser), std::move(distance_field),
                               speed);
}

}  // namespace mcb
