#pragma once
// Grid-mapping trials (filter type "grid-mapping"): a log-odds occupancy map (log_odds_map.h) is
// built from the source's simulated laser scans (laser_simulator.h) placed at the poses of a
// pose source, and compared with the truth map at the end of the trial (stats/map_metrics.h).
//
// Pose sources: kTruth (the simulated truth: the map's error is the laser's alone), kOdometry
// (the run's odometry in the map frame, dead reckoning from the first pose: what odometry drift
// does to a map), kEstimate (the per-step estimate of another planar trial runner, `estimator`,
// run first on the same trial: what localisation error does to a map; its run is the same
// because a source's run is pure in (seed, trial)). Scans are taken at the laser's rate from time 0 on; the truth and the pose
// source at a scan's time are interpolated linearly between the two steps around it (heading
// along the shorter arc). Scan j of trial k is drawn with (seed, k, j) (laser_simulator.h).
//
// Per step the trial reports the pose source as the estimate (position and heading metrics as
// any filter; no covariance, so no NEES; with kEstimate, the estimator's own records and
// per-trial metrics, NEES included); at the end the map metrics (map_*), and ate_rmse and
// rpe_rmse of the pose source over the steps (stats/trajectory_error.h, delta rpe_delta_s).
// With alignment kTrajectory (the default) the map is built at the scans' poses moved by the
// rigid motion that aligns them with the truth's (map_metrics.h), and that map is scored and
// traced; the pose source truth is mapped as it is.
// The map is updated in place: integrating a scan allocates nothing.
#include <memory>

#include "mcb/core/input_error.h"
#include "mcb/robots/planar/log_odds_map.h"
#include "mcb/robots/planar/planar_source.h"
#include "mcb/runner/trial.h"
#include "mcb/stats/map_metrics.h"

namespace mcb {

enum class MapPoseSource { kTruth, kOdometry, kEstimate };

struct GridMappingParams {
  MapPoseSource pose_source = MapPoseSource::kTruth;
  LogOddsMapParams mapper;
  MapThresholds thresholds;   // for the built map (the truth map was classified by its YAML)
  double rpe_delta_s = 1.0;   // Sturm et al.'s delta, as a time
  // Where the map is scored (map_metrics.h); the truth pose source needs no alignment.
  MapAlignment alignment = MapAlignment::kTrajectory;
};

// Needs a source with a laser (an InputError at /scenario/source otherwise). `estimator`: the
// trial runner of the pose source kEstimate (over the same scenario), null otherwise.
Expected<std::shared_ptr<const TrialRunner>> MakeGridMappingTrialRunner(
    std::shared_ptr<const PlanarSource> source, const GridMappingParams& params,
    std::shared_ptr<const TrialRunner> estimator = nullptr);

}  // namespace mcb
