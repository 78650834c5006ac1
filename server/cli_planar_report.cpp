// `mcbench calibrate --robot planar [--data ROOT] [--run PATH] [--beacons PATH]`: what the
// planar models take from the recorded run, as a readable report: reference cleaning (steps
// excluded per rule), the camera-to-base offset, and the noise model the simulator draws from.
#include <cstdio>

#include "cli_args.h"
#include "cli_common.h"
#include "commands.h"
#include "mcb/robots/planar/beacon_map_reader.h"
#include "mcb/robots/planar/planar_log_reader.h"
#include "mcb/robots/planar/camera_offset.h"
#include "mcb/robots/planar/planar_noise_fit.h"

namespace mcb::cli {

int PlanarCalibrateReport(const Args& args) {
  std::string error;
  auto data = LoadDataRoot(args.Get("data"), &error);
  if (!data) {
    PrintError("calibrate", error);
    return kExitBadInput;
  }
  const std::string run_rel = args.Get("run", "enmt482/planar/data.csv");
  const std::string map_rel = args.Get("beacons", "enmt482/planar/beacon_map.csv");
  auto run_file = data->ResolveFile(run_rel, "--run");
  auto map_file = run_file.ok() ? data->ResolveFile(map_rel, "--beacons") : run_file;
  if (!run_file.ok() || !map_file.ok()) {
    PrintError("calibrate", Describe(!run_file.ok() ? run_file.error() : map_file.error()));
    return kExitBadInput;
  }
  auto run = ReadPlanarLog(*run_file, run_rel);
  auto map = run.ok() ? ReadBeaconMap(*map_file, map_rel) : Expected<BeaconMap>(run.error());
  if (!run.ok() || !map.ok()) {
    PrintError("calibrate", Describe(!run.ok() ? run.error() : map.error()));
    return kExitBadInput;
  }
  std::printf("Planar run %s: %zu steps, %zu sightings, %zu beacons in %s\n", run_rel.c_str(),
              run->steps.size(), run->sightings.size(), map->beacons.size(), map_rel.c_str());
  std::printf("Reference (SLAM) cleaning: %llu steps excluded by the 2 m jump rule, %llu by the "
              "glitch rule\n  rule: %s\n",
              static_cast<unsigned long long>(run->reference_jumps_excluded),
              static_cast<unsigned long long>(run->reference_glitches_excluded),
              run->reference_rule.c_str());
  const CameraOffsetFit cam = EstimateCameraOffset(*run, *map);
  std::printf("Camera in base frame: x %+.4f m, y %+.4f m, theta %+.4f rad (%zu sightings, %zu "
              "inliers, %s)\n",
              cam.camera_in_base.x_m, cam.camera_in_base.y_m, cam.camera_in_base.heading_rad,
              cam.sightings_used, cam.inliers, cam.converged ? "converged" : "NOT converged");
  const PlanarNoiseFit fit = FitPlanarNoise(*run, *map, cam.camera_in_base);
  std::printf("Noise model (odometry and sightings, used by the simulated source):\n%s\n",
              fit.Describe().c_str());
  return kExitOk;
}

}  // namespace mcb::cli
