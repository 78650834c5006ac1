#pragma once
// rbpf-slam trials (filter type "rbpf-slam"): the SLAM estimator (rbpf_slam.h) runs on the
// source's simulated laser scans (laser_simulator.h) and its odometry, building its own maps,
// and is scored as a mapper and as a localiser.
//
// Scans are taken at the laser's rate as in grid-mapping (grid_mapping_trial.h: scan j of trial
// k drawn with (seed, k, j), the odometry at a scan's time interpolated between the steps around
// it), and handed to the filter, which processes those its update rule selects. The filter
// starts at the first step's odometry pose (in the map frame, as grid-mapping's odometry pose
// source) and draws from the trial's filter stream (Purpose::kFilter).
//
// Per step the trial reports the filter's estimate at the step's odometry (position and heading
// metrics; no covariance, so no NEES); at the end: the map metrics (map_*) of the best
// particle's map against the truth map (with alignment kTrajectory, the default: that map
// rebuilt from its processed scans at its path's poses moved by the rigid motion that aligns
// the path with the truth's at those scans, map_metrics.h; kNone: the particle's map itself), ate_rmse and rpe_rmse of the per-step estimates
// (stats/trajectory_error.h), relation_error_m of the best particle's path at its processed
// scans against the truth there (relations within the laser's max range), resamples and
// ess_mean over the processed scans.
#include <memory>

#include "mcb/core/input_error.h"
#include "mcb/robots/planar/planar_source.h"
#include "mcb/robots/planar/rbpf_slam.h"
#include "mcb/runner/trial.h"
#include "mcb/stats/map_metrics.h"

namespace mcb {

struct RbpfSlamTrialParams {
  RbpfSlamParams slam;
  MapThresholds thresholds;  // for the built map (map_server's defaults)
  double rpe_delta_s = 1.0;  // Sturm et al.'s delta, as a time
  MapAlignment alignment = MapAlignment::kTrajectory;  // where the map is scored (map_metrics.h)
};

// Needs a source with a laser (an InputError at /scenario/source otherwise).
Expected<std::shared_ptr<const TrialRunner>> MakeRbpfSlamTrialRunner(
    std::shared_ptr<const PlanarSource> source, const RbpfSlamTrialParams& params);

}  // namespace mcb
