// The rbpf-slam filter type (rbpf_slam_point.h; the trials: rbpf_slam_trial.h).
#include "robots/planar/rbpf_slam_point.h"

#include "mcb/robots/planar/lab_calibrated_noise.h"
#include "mcb/robots/planar/rbpf_slam_trial.h"
#include "core/field_reader.h"
#include "runner/bound_params.h"
#include "robots/planar/planar_source_builder.h"

namespace mcb {
namespace {

BoundTable<RbpfSlamTrialParams> RbpfSlamTable() {
  using P = RbpfSlamTrialParams;
  BoundTable<P> t;
  t.Int<int>("particles", [](P& p) -> int& { return p.slam.particles; }, 1, 1000, "",
             "particles, each with its own pose, map and path (the memory and time bound)");
  t.Double("resample_threshold", [](P& p) -> double& { return p.slam.resample_threshold; }, 0, 1, "",
           "resample when the effective sample size falls below this fraction of the particles "
           "(gmapping's resampleThreshold)");
  t.Double("linear_update_m", [](P& p) -> double& { return p.slam.linear_update_m; }, 0, 100, "m",
           "process a scan once the odometry has moved this far since the last one (linearUpdate)");
  t.Double("angular_update_rad", [](P& p) -> double& { return p.slam.angular_update_rad; }, 0, 10, "rad",
           "... or turned this far (angularUpdate)");
  t.Enum<SlamMotionNoise>("motion_noise", [](P& p) -> SlamMotionNoise& { return p.slam.motion_noise; },
                          {{"gmapping", SlamMotionNoise::kGmapping}, {"calibrated", SlamMotionNoise::kCalibrated}},
                          "the motion model: \"gmapping\" (srr ... stt below, per increment since the last "
                          "processed scan) or \"calibrated\" (the planar calibration's odometry model, "
                          "the filters' and the simulator's, propagated over the steps since then; srr ... "
                          "stt unused)");
  t.Double("srr", [](P& p) -> double& { return p.slam.srr; }, 0, 10, "",
           "motion noise: translation per translation (gmapping's)");
  t.Double("srt", [](P& p) -> double& { return p.slam.srt; }, 0, 10, "rad/m",
           "motion noise: rotation per translation");
  t.Double("str", [](P& p) -> double& { return p.slam.str; }, 0, 10, "m/rad",
           "motion noise: translation per rotation");
  t.Double("stt", [](P& p) -> double& { return p.slam.stt; }, 0, 10, "",
           "motion noise: rotation per rotation");
  t.Double("match_sigma_m", [](P& p) -> double& { return p.slam.match.sigma_m; }, 1e-4, 10, "m",
           "scan matcher: sigma of a beam end point's distance to the map's surface (the sides "
           "between occupied and free cells; truncated at 2 sigma or one cell)");
  t.Int<int>("match_beams", [](P& p) -> int& { return p.slam.match.match_beams; }, 1, 100000, "",
             "scan matcher: beams scored per scan (nav2's subsampling)");
  t.Double("likelihood_gain", [](P& p) -> double& { return p.slam.match.likelihood_gain; }, 1e-3, 1e3, "",
           "the scan's log-likelihood is divided by this (gmapping's ogain)");
  t.Enum<MapAlignment>("map_alignment", [](P& p) -> MapAlignment& { return p.alignment; },
                       {{"trajectory", MapAlignment::kTrajectory}, {"none", MapAlignment::kNone}},
                       "where the map metrics score the built map: \"trajectory\", after the rigid motion that best aligns the best particle's path with the truth's (ate_rmse's alignment); \"none\", in the frame it was built in");
  return t;
}

}  // namespace

FilterInfo RbpfSlamFilterInfo() {
  return FilterInfo{"planar", "rbpf-slam",
                    "Rao-Blackwellised particle-filter SLAM with a scan-matching proposal and "
                    "copy-on-write per-particle maps (Grisetti et al. 2007, gmapping)",
                    RbpfSlamTable().Describe(RbpfSlamTrialParams{}), "built-in", nullptr, {}};
}

Expected<TrialRunnerPtr> BuildRbpfSlamPoint(const nlohmann::json& scenario,
                                            const nlohmann::json& filter, const BuildContext& ctx) {
  RbpfSlamTrialParams p;
  p.slam.calibrated = LabCalibratedOdometry();
  if (auto err = RbpfSlamTable().Read(filter, "/filter", &p)) return *err;
  auto source = BuildPlanarSource(scenario, ctx);
  if (!source) return source.error();
  return MakeRbpfSlamTrialRunner(*source, p);
}

}  // namespace mcb
