// MRCLAM scenario -> PlanarSource (fields: mrclam_source_builder.h).
#include "robots/planar/mrclam_source_builder.h"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "core/field_reader.h"
#include "mcb/robots/planar/mrclam_noise_fit.h"
#include "mcb/robots/planar/planar_crlb.h"
#include "mcb/robots/planar/mrclam_reader.h"
#include "mcb/robots/planar/mrclam_run.h"
#include "mcb/robots/planar/mrclam_simulator.h"

namespace mcb {
namespace {

struct MrclamSpec {
  bool simulated = false;
  std::string dataset;
  int subject = 0;
  std::vector<int> fit_subjects, sim_fit_subjects, correlation_subjects, sensor_fit_subjects;
  MrclamRunOptions run;
  double start_s = 0.0, duration_s = 1e12;
  double sensor_noise_scale = 1.0, odometry_noise_scale = 1.0;
  bool sighting_correlation = true, odometry_correlation = true;
  bool first_order_response = false;  // odometry_response
};

// A loaded run with its map (per dataset, subject and run options; cached per job).
struct LoadedRun {
  PlanarRun run;
  BeaconMap map;
};

class MrclamSource final : public PlanarSource {
 public:
  MrclamSource(std::shared_ptr<const PlanarRun> run, std::shared_ptr<const BeaconMap> map,
               std::shared_ptr<const MrclamNoiseFit> fit,
               std::shared_ptr<const MrclamSimulator> sim)
      : run_(std::move(run)), map_(std::move(map)), fit_(std::move(fit)), sim_(std::move(sim)) {}
  std::shared_ptr<const PlanarRun> Generate(std::uint64_t seed, std::uint64_t trial) const override {
    if (sim_ == nullptr) return run_;
    Rng world = MakeStream(seed, trial, Purpose::kWorld);
    return std::make_shared<const PlanarRun>(sim_->Generate(world));
  }
  const BeaconMap& beacons() const override { return *map_; }
  const OccupancyGrid* grid() const override { return nullptr; }
  Pose2 camera_in_base() const override { return {}; }  // range and bearing from the centre
  bool has_truth() const override { return true; }
  const MrclamNoiseFit* fitted_noise() const override { return fit_.get(); }
  std::vector<StepBound> Bound(const PlanarRun& run) const override {
    if (sim_ == nullptr) return {};
    // The bound counts independent errors: a world drawing serially correlated ones (the
    // default) has no bound here, as a recording has none.
    const MrclamNoiseFit& n = sim_->noise();
    if (n.correlation.Active() || n.odometry_correlation.forward_fraction > 0.0 ||
        n.odometry_correlation.turn_fraction > 0.0)
      return {};
    return MrclamSimulatorBound(run, *map_, n);
  }

 private:
  std::shared_ptr<const PlanarRun> run_;
  std::shared_ptr<const BeaconMap> map_;
  std::shared_ptr<const MrclamNoiseFit> fit_;
  std::shared_ptr<const MrclamSimulator> sim_;
};

void ReadSubjects(FieldReader& s, const char* key, std::vector<int>* out) {
  std::vector<double> v;
  s.DoubleList(key, &v, 0, 1, 5);
  if (s.failed() || !s.Has(key)) return;
  if (v.empty()) s.Fail(key, "expected at least one robot subject (1..5)");
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] != static_cast<int>(v[i])) {
      s.FailAt(key, i, "expected an integer subject 1..5, got " + Num(v[i]));
      return;
    }
    out->push_back(static_cast<int>(v[i]));
  }
  std::sort(out->begin(), out->end());
  out->erase(std::unique(out->begin(), out->end()), out->end());
}

// The sightings' serial correlation of a fit (source field correlation_subjects).
void TakeSightingCorrelation(const MrclamNoiseFit& from, MrclamNoiseFit* to) {
  to->correlation = from.correlation;
}

// The whole sighting model of a fit: biases, sigmas, tail, correlation, the robot-to-robot spread
// of the range calibration, camera latency (source field sensor_fit_subjects); the odometry, its
// spread and its latency stay.
void TakeSightingModel(const MrclamNoiseFit& from, MrclamNoiseFit* to) {
  MrclamNoiseFit out = from;
  out.subjects = to->subjects;
  out.windows = to->windows;
  out.odometry = to->odometry;
  out.odometry_turn_split = to->odometry_turn_split;
  out.odometry_correlation = to->odometry_correlation;
  out.v_scale_spread = to->v_scale_spread;
  out.w_scale_spread = to->w_scale_spread;
  out.turn_per_m_spread = to->turn_per_m_spread;
  out.odometry_window_s = to->odometry_window_s;
  out.odometry_delay_s = to->odometry_delay_s;
  out.odometry_time_constant_s = to->odometry_time_constant_s;
  *to = std::move(out);
}

std::string Join(const std::vector<int>& v) {
  std::string s;
  for (int x : v) s += (s.empty() ? "" : ",") + std::to_string(x);
  return s;
}

// The part [start_s, start_s + duration_s] of a run, times from its new first step.
PlanarRun Cut(const PlanarRun& run, double start_s, double duration_s) {
  PlanarRun out;
  out.odometry_kind = run.odometry_kind;
  out.sighting_kind = run.sighting_kind;
  out.reference_rule = run.reference_rule;
  double t0 = 0.0;
  for (const PlanarStep& s : run.steps) {
    if (s.time_s < start_s || s.time_s > start_s + duration_s) continue;
    if (out.steps.empty()) t0 = s.time_s;
    PlanarStep c = s;
    c.time_s = s.time_s - t0;
    c.first_sighting = static_cast<std::uint32_t>(out.sightings.size());
    for (std::uint32_t k = 0; k < s.sighting_count; ++k)
      out.sightings.push_back(run.sightings[s.first_sighting + k]);
    out.steps.push_back(c);
  }
  return out;
}

}  // namespace

bool IsMrclamScenario(const nlohmann::json& scenario) {
  if (!scenario.is_object() || !scenario.contains("source")) return false;
  const auto& src = scenario["source"];
  return src.is_object() && src.contains("format") && src["format"].is_string() &&
         src["format"].get<std::string>() == "mrclam";
}

Expected<std::shared_ptr<const PlanarSource>> BuildMrclamSource(const nlohmann::json& scenario,
                                                                const BuildContext& ctx) {
  FieldReader r(scenario, "/scenario");
  r.Accept("robot");
  r.Accept("source");
  if (r.Has("events"))
    r.Fail("events", "events are not supported on MRCLAM sources (a recorded truth cannot be "
                     "kidnapped); remove \"events\"");
  if (auto err = r.Finish()) return *err;

  MrclamSpec spec;
  FieldReader s(*r.Raw("source"), "/scenario/source");
  s.Enum("type", &spec.simulated, {{"recorded", false}, {"simulated", true}}, /*required=*/true);
  std::string format;
  s.String("format", &format, /*required=*/true);
  s.String("dataset", &spec.dataset, /*required=*/true);
  s.Int("subject", &spec.subject, 1, 5, /*required=*/true);
  ReadSubjects(s, "fit_subjects", &spec.fit_subjects);
  ReadSubjects(s, "correlation_subjects", &spec.correlation_subjects);
  ReadSubjects(s, "sensor_fit_subjects", &spec.sensor_fit_subjects);
  if (spec.simulated) {
    ReadSubjects(s, "sim_fit_subjects", &spec.sim_fit_subjects);
    s.Double("sensor_noise_scale", &spec.sensor_noise_scale, 0.0, 100.0);
    s.Double("odometry_noise_scale", &spec.odometry_noise_scale, 0.0, 100.0);
    s.Bool("sighting_correlation", &spec.sighting_correlation);
    s.Bool("odometry_correlation", &spec.odometry_correlation);
  }
  s.Double("truth_max_gap_s", &spec.run.truth_max_gap_s, 0.0, 60.0);
  spec.run.odometry_delay_s = -1.0;  // fitted
  s.Double("odometry_delay_s", &spec.run.odometry_delay_s, 0.0, 5.0);
  s.Enum("odometry_response", &spec.first_order_response,
         {{"delay", false}, {"first_order", true}});
  spec.run.odometry_time_constant_s = -1.0;  // fitted (first_order)
  s.Double("odometry_time_constant_s", &spec.run.odometry_time_constant_s, 0.0, 5.0);
  if (s.Has("odometry_time_constant_s") && !spec.first_order_response)
    s.Fail("odometry_time_constant_s",
           "a time constant needs \"odometry_response\": \"first_order\" (the delay alone has none)");
  spec.run.sighting_delay_s = -1.0;  // fitted
  s.Double("sighting_delay_s", &spec.run.sighting_delay_s, 0.0, 5.0);
  s.Bool("keep_robot_sightings", &spec.run.keep_robot_sightings);
  s.Double("start_s", &spec.start_s, 0.0, 1e7);
  s.Double("duration_s", &spec.duration_s, 1.0, 1e12);
  if (auto err = s.Finish()) return *err;

  auto barcodes = ctx.data.ResolveFile(spec.dataset + "/Barcodes.dat", "/scenario/source/dataset");
  if (!barcodes) {
    return InputError{"/scenario/source/dataset",
                      "\"" + spec.dataset + "\" is not an MRCLAM dataset directory under the data "
                      "root (no Barcodes.dat): " + barcodes.error().message};
  }
  const std::filesystem::path dir = barcodes->parent_path();
  const std::vector<int> available = MrclamSubjects(dir);
  auto check = [&](const std::vector<int>& subjects, const std::string& field) -> std::optional<InputError> {
    for (int n : subjects)
      if (std::find(available.begin(), available.end(), n) == available.end())
        return InputError{"/scenario/source/" + field,
                          "robot " + std::to_string(n) + " has no Robot" + std::to_string(n) +
                              "_{Odometry,Measurement,Groundtruth}.dat in " + spec.dataset +
                              " (robots there: " + Join(available) + ")"};
    return std::nullopt;
  };
  if (auto err = check({spec.subject}, "subject")) return *err;
  if (auto err = check(spec.fit_subjects, "fit_subjects")) return *err;
  if (auto err = check(spec.sim_fit_subjects, "sim_fit_subjects")) return *err;
  if (auto err = check(spec.correlation_subjects, "correlation_subjects")) return *err;
  if (auto err = check(spec.sensor_fit_subjects, "sensor_fit_subjects")) return *err;
  if (spec.fit_subjects.empty()) {
    for (int n : available)
      if (n != spec.subject) spec.fit_subjects.push_back(n);
    if (spec.fit_subjects.empty()) spec.fit_subjects.push_back(spec.subject);
  }
  if (spec.sim_fit_subjects.empty()) spec.sim_fit_subjects.push_back(spec.subject);

  const std::string dir_key = dir.string() + "|";
  auto record = [&](int subject) {
    return ctx.cache.GetOrBuild<MrclamRecording>(
        "mrclam-recording|" + dir_key + std::to_string(subject),
        [&]() -> Expected<std::shared_ptr<const MrclamRecording>> {
          for (const char* f : {"Barcodes.dat", "Landmark_Groundtruth.dat"})
            if (auto err = ctx.data.VerifyAgainstManifest(dir / f)) return *err;
          for (const char* kind : {"Odometry", "Measurement", "Groundtruth"}) {
            const auto f = dir / ("Robot" + std::to_string(subject) + "_" + kind + ".dat");
            if (auto err = ctx.data.VerifyAgainstManifest(f)) return *err;
          }
          auto rec = ReadMrclamRecording(dir, spec.dataset, subject);
          if (!rec) return rec.error();
          return std::make_shared<const MrclamRecording>(std::move(*rec));
        });
  };
  // The given robots' recordings for a fit, as the fits take them; `held` keeps them alive.
  auto recordings_of = [&](const std::vector<int>& subjects,
                           std::vector<std::shared_ptr<const MrclamRecording>>* held)
      -> Expected<std::vector<const MrclamRecording*>> {
    std::vector<const MrclamRecording*> ptrs;
    for (int n : subjects) {
      auto got = record(n);
      if (!got) return got.error();
      held->push_back(*got);
      ptrs.push_back(got->get());
    }
    return ptrs;
  };
  // The odometry delay: given, or fitted on the fit robots.
  // A latency fitted on the given robots (cached per dataset and robot set), unless the spec
  // sets it (override >= 0).
  auto fitted_delay = [&](const std::vector<int>& subjects, double override_s, const char* key,
                          double (*fit)(const std::vector<const MrclamRecording*>&)) -> Expected<double> {
    if (override_s >= 0.0) return override_s;
    auto d = ctx.cache.GetOrBuild<double>(
        std::string(key) + "|" + dir_key + Join(subjects), [&]() -> Expected<std::shared_ptr<const double>> {
          std::vector<std::shared_ptr<const MrclamRecording>> recs;
          auto ptrs = recordings_of(subjects, &recs);
          if (!ptrs) return ptrs.error();
          return std::make_shared<const double>(fit(*ptrs));
        });
    if (!d) return d.error();
    return **d;
  };
  // The odometry's response (delay, time constant): the delay alone (time constant 0), or the
  // delay and the first-order lag fitted together; a given field overrides its fitted value.
  auto response_of = [&](const std::vector<int>& subjects) -> Expected<MrclamOdometryResponse> {
    if (!spec.first_order_response) {
      auto d = fitted_delay(subjects, spec.run.odometry_delay_s, "mrclam-delay", &FitMrclamOdometryDelay);
      if (!d) return d.error();
      return MrclamOdometryResponse{*d, 0.0};
    }
    MrclamOdometryResponse out{spec.run.odometry_delay_s, spec.run.odometry_time_constant_s};
    if (out.delay_s >= 0.0 && out.time_constant_s >= 0.0) return out;
    auto fitted = ctx.cache.GetOrBuild<MrclamOdometryResponse>(
        "mrclam-response|" + dir_key + Join(subjects),
        [&]() -> Expected<std::shared_ptr<const MrclamOdometryResponse>> {
          std::vector<std::shared_ptr<const MrclamRecording>> recs;
          auto ptrs = recordings_of(subjects, &recs);
          if (!ptrs) return ptrs.error();
          return std::make_shared<const MrclamOdometryResponse>(FitMrclamOdometryResponse(*ptrs));
        });
    if (!fitted) return fitted.error();
    if (out.delay_s < 0.0) out.delay_s = (*fitted)->delay_s;
    if (out.time_constant_s < 0.0) out.time_constant_s = (*fitted)->time_constant_s;
    return out;
  };
  auto sighting_delay_of = [&](const std::vector<int>& subjects) {
    return fitted_delay(subjects, spec.run.sighting_delay_s, "mrclam-sighting-delay", &FitMrclamSightingDelay);
  };
  auto load = [&](int subject, MrclamOdometryResponse response, double sighting_delay) {
    MrclamRunOptions options = spec.run;
    options.odometry_delay_s = response.delay_s;
    options.odometry_time_constant_s = response.time_constant_s;
    options.sighting_delay_s = sighting_delay;
    return ctx.cache.GetOrBuild<LoadedRun>(
        "mrclam-run|" + dir_key + Num(options.truth_max_gap_s) + "|" +
            (options.keep_robot_sightings ? "robots" : "landmarks") + "|" +
            Num(response.delay_s) + "|" + Num(response.time_constant_s) + "|" +
            Num(sighting_delay) + "|" + std::to_string(subject),
        [&]() -> Expected<std::shared_ptr<const LoadedRun>> {
          auto rec = record(subject);
          if (!rec) return rec.error();
          auto out = std::make_shared<LoadedRun>();
          out->run = BuildMrclamRun(**rec, options);
          out->map = MrclamBeaconMap(**rec);
          return std::shared_ptr<const LoadedRun>(std::move(out));
        });
  };
  auto fit_on = [&](const std::vector<int>& subjects) -> Expected<std::shared_ptr<const MrclamNoiseFit>> {
    auto response = response_of(subjects);
    if (!response) return response.error();
    auto sdelay = sighting_delay_of(subjects);
    if (!sdelay) return sdelay.error();
    return ctx.cache.GetOrBuild<MrclamNoiseFit>(
        "mrclam-fit|" + dir_key + Num(spec.run.truth_max_gap_s) + "|" + Num(response->delay_s) +
            "|" + Num(response->time_constant_s) + "|" + Num(*sdelay) + "|" +
            (spec.run.keep_robot_sightings ? "robots" : "landmarks") + "|" + Join(subjects),
        [&]() -> Expected<std::shared_ptr<const MrclamNoiseFit>> {
          std::vector<std::shared_ptr<const LoadedRun>> loaded;
          std::vector<const PlanarRun*> runs;
          for (int n : subjects) {
            auto l = load(n, *response, *sdelay);
            if (!l) return l.error();
            loaded.push_back(*l);
            runs.push_back(&(*l)->run);
          }
          MrclamNoiseFit f = FitMrclamNoise(runs, subjects, loaded.front()->map);
          f.odometry_delay_s = response->delay_s;
          f.odometry_time_constant_s = response->time_constant_s;
          f.sighting_delay_s = *sdelay;
          return std::make_shared<const MrclamNoiseFit>(std::move(f));
        });
  };
  auto fit = fit_on(spec.fit_subjects);
  if (!fit) return fit.error();
  // Parts of the fit from other robots (e.g. the subject's own sightings against its own Vicon
  // truth, no filter output): `take` copies them from that fit into the held-out one.
  auto mix = [&](const std::vector<int>& subjects,
                 void (*take)(const MrclamNoiseFit&, MrclamNoiseFit*)) -> std::optional<InputError> {
    if (subjects.empty() || subjects == spec.fit_subjects) return std::nullopt;
    auto other = fit_on(subjects);
    if (!other) return other.error();
    auto mixed = std::make_shared<MrclamNoiseFit>(**fit);
    take(**other, mixed.get());
    fit = std::shared_ptr<const MrclamNoiseFit>(std::move(mixed));
    return std::nullopt;
  };
  if (auto err = mix(spec.correlation_subjects, &TakeSightingCorrelation)) return *err;
  if (auto err = mix(spec.sensor_fit_subjects, &TakeSightingModel)) return *err;
  auto own = load(spec.subject,
                  {(*fit)->odometry_delay_s, (*fit)->odometry_time_constant_s},
                  (*fit)->sighting_delay_s);
  if (!own) return own.error();
  auto run = std::make_shared<const PlanarRun>(Cut((*own)->run, spec.start_s, spec.duration_s));
  if (run->steps.size() < 2) {
    return InputError{"/scenario/source/start_s",
                      "start_s = " + Num(spec.start_s) + " and duration_s = " + Num(spec.duration_s) +
                          " leave " + std::to_string(run->steps.size()) + " steps of robot " +
                          std::to_string(spec.subject) + "'s run (" +
                          Num((*own)->run.steps.back().time_s) + " s long)"};
  }
  auto map = std::make_shared<const BeaconMap>((*own)->map);
  if (!spec.simulated)
    return std::shared_ptr<const PlanarSource>(std::make_shared<const MrclamSource>(run, map, *fit, nullptr));
  auto sim_fit = fit_on(spec.sim_fit_subjects);
  if (!sim_fit) return sim_fit.error();
  MrclamNoiseFit noise = **sim_fit;
  noise.range_sigma_per_m *= spec.sensor_noise_scale;
  noise.bearing_sigma_rad *= spec.sensor_noise_scale;
  const double q = spec.odometry_noise_scale * spec.odometry_noise_scale;
  noise.odometry.q_v_m2ps *= q;
  noise.odometry.q_w_rad2ps *= q;
  if (!spec.sighting_correlation) noise.correlation = SightingCorrelation{};
  if (!spec.odometry_correlation) noise.odometry_correlation = OdometryCorrelation{};
  auto sim = std::make_shared<const MrclamSimulator>(*run, *map, noise);
  return std::shared_ptr<const PlanarSource>(std::make_shared<const MrclamSource>(run, map, *fit, sim));
}

}  // namespace mcb
