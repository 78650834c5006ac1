#pragma once
// What the mapping trials (grid-mapping: grid_mapping_trial.h; rbpf-slam: rbpf_slam_trial.h)
// share: the scan schedule along a run, the truth map's classes, the trace's map and the map
// metrics. Private to the engine.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "mcb/core/angle.h"
#include "mcb/robots/planar/grid_geometry.h"
#include "mcb/robots/planar/occupancy_grid.h"
#include "mcb/robots/planar/planar_types.h"
#include "mcb/runner/trial_map.h"
#include "mcb/stats/map_metrics.h"
#include "mcb/stats/step_record.h"
#include "mcb/stats/trial_metrics.h"

namespace mcb {

// a + f (b - a), the heading along the shorter arc.
inline Pose2 InterpolatePose(const Pose2& a, const Pose2& b, double f) {
  return {a.x_m + f * (b.x_m - a.x_m), a.y_m + f * (b.y_m - a.y_m),
          WrapAngle(a.heading_rad + f * AngleDiff(b.heading_rad, a.heading_rad))};
}

// The scans up to step k of a run: scans are taken every scan_dt_s from time 0 on (step 0 takes
// scan 0); the truth and `poses` (one per step) at a scan's time are interpolated between the
// two steps around it. visit(scan, truth, pose) for each scan not yet taken (*scan: the next
// scan's number, advanced).
template <class Visit>
void TakeScansUpToStep(const std::vector<PlanarStep>& steps, const std::vector<Pose2>& poses,
                       std::size_t k, double scan_dt_s, std::uint32_t* scan, Visit&& visit) {
  if (k == 0) {
    visit((*scan)++, steps[0].reference, poses[0]);
    return;
  }
  const PlanarStep& step = steps[k];
  const PlanarStep& prev = steps[k - 1];
  const double span_s = step.time_s - prev.time_s;
  while (*scan * scan_dt_s <= step.time_s) {
    const double f = span_s > 0.0 ? std::clamp((*scan * scan_dt_s - prev.time_s) / span_s, 0.0, 1.0) : 1.0;
    const std::uint32_t j = (*scan)++;
    visit(j, InterpolatePose(prev.reference, step.reference, f), InterpolatePose(poses[k - 1], poses[k], f));
  }
}

// One scan of a mapping trial: its number, the truth and the pose it is mapped at.
struct MapScan {
  std::uint32_t scan = 0;
  Pose2 truth, pose;
};

// The scans' poses moved by the rigid motion that best aligns them with the truth's (ATE's,
// trajectory_error.h); unchanged with fewer than two scans.
void AlignMapScans(std::vector<MapScan>* scans);

// The truth grid's classes in the metrics' terms.
std::vector<MapCell> TruthMapCells(const OccupancyGrid& truth);

// A built map (probabilities on `geometry`) as the trace reports it.
TrialMap MakeTrialMap(const GridGeometry& geometry, const std::vector<double>& probability,
                      const MapThresholds& thresholds);

// The step record of a mapping trial's pose `estimate` at step k (no covariance); truth, position
// and heading errors when `has_truth`.
StepRecord PoseStepRecord(std::size_t k, const PlanarStep& step, const Pose2& estimate, bool has_truth);

// map_coverage ... map_nn_error_m of `out` from `scores`.
void SetMapMetrics(const MapScores& scores, TrialOutcome* out);

}  // namespace mcb
