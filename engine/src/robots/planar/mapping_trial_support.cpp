// What the mapping trials share (mapping_trial_support.h).
#include "robots/planar/mapping_trial_support.h"

#include <cmath>

#include "mcb/stats/trajectory_error.h"

namespace mcb {

void AlignMapScans(std::vector<MapScan>* scans) {
  std::vector<TimedPose2> truth, pose;
  truth.reserve(scans->size());
  pose.reserve(scans->size());
  for (const MapScan& m : *scans) {
    truth.push_back({0.0, m.truth.x_m, m.truth.y_m, m.truth.heading_rad});
    pose.push_back({0.0, m.pose.x_m, m.pose.y_m, m.pose.heading_rad});
  }
  const RigidAlignment2 al = AlignTrajectory(truth, pose);
  for (std::size_t i = 0; i < scans->size(); ++i) {
    const TimedPose2 q = al.Apply(pose[i]);
    (*scans)[i].pose = {q.x_m, q.y_m, q.heading_rad};
  }
}

std::vector<MapCell> TruthMapCells(const OccupancyGrid& g) {
  std::vector<MapCell> cells(static_cast<std::size_t>(g.width()) * static_cast<std::size_t>(g.height()));
  for (int r = 0; r < g.height(); ++r)
    for (int c = 0; c < g.width(); ++c) {
      const OccupancyGrid::Cell k = g.CellAt(c, r);
      cells[static_cast<std::size_t>(r) * static_cast<std::size_t>(g.width()) + static_cast<std::size_t>(c)] =
          k == OccupancyGrid::Cell::kFree ? MapCell::kFree
          : k == OccupancyGrid::Cell::kOccupied ? MapCell::kOccupied : MapCell::kUnknown;
    }
  return cells;
}

TrialMap MakeTrialMap(const GridGeometry& g, const std::vector<double>& probability,
                      const MapThresholds& thresholds) {
  TrialMap t;
  t.width = g.width;
  t.height = g.height;
  t.resolution_m = g.resolution_m;
  t.origin_x_m = g.origin_x_m;
  t.origin_y_m = g.origin_y_m;
  t.placement = {g.grid_in_map.x_m, g.grid_in_map.y_m, g.grid_in_map.heading_rad};
  t.occupied_thresh = thresholds.occupied;
  t.free_thresh = thresholds.free;
  t.probability = probability;
  return t;
}

StepRecord PoseStepRecord(std::size_t k, const PlanarStep& step, const Pose2& est, bool has_truth) {
  StepRecord r;
  r.step = k;
  r.time_s = step.time_s;
  r.estimate = {est.x_m, est.y_m, est.heading_rad};
  r.odometry = {step.odom.x_m, step.odom.y_m, step.odom.heading_rad};
  r.has_truth = has_truth;
  if (r.has_truth) {
    const Pose2& t = step.reference;
    r.truth = {t.x_m, t.y_m, t.heading_rad};
    r.position_error_m = std::hypot(est.x_m - t.x_m, est.y_m - t.y_m);
    r.heading_error_rad = AngleDiff(est.heading_rad, t.heading_rad);
  }
  return r;
}

void SetMapMetrics(const MapScores& s, TrialOutcome* out) {
  auto set = [out](Metric m, double v) { out->metrics[static_cast<std::size_t>(m)] = v; };
  set(Metric::kMapCoverage, s.coverage);
  set(Metric::kMapAccuracy, s.accuracy);
  set(Metric::kMapPrecision, s.precision);
  set(Metric::kMapRecall, s.recall);
  set(Metric::kMapIou, s.iou);
  set(Metric::kMapKappa, s.kappa);
  set(Metric::kMapScore, s.score);
  set(Metric::kMapNnError, s.nn_error_m);
}

}  // namespace mcb
