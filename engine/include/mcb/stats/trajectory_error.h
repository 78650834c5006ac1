#pragma once
// Trajectory errors of an estimated planar path against the truth (Sturm et al., "A benchmark
// for the evaluation of RGB-D SLAM systems", IROS 2012, section VI), on matched samples (entry i
// of both paths is the same time). Units m, rad, s.
//   ATE: the estimate is first aligned to the truth by the rigid motion (rotation and
//        translation, no scale) minimising the squared position residuals (Horn 1987's closed
//        form, in 2-D), then RMSE of the position residuals (Sturm eq. 3-4).
//   RPE: for each i, j the first sample at least delta_s after i, the relative pose error
//        E_i = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) (Q truth, P estimate; Sturm eq. 1); the RMSE of its
//        translation over all such pairs (eq. 2). The drift of the estimate over delta_s.
//   Relation error (Kuemmerle et al., "On measuring the accuracy of SLAM algorithms", Autonomous
//        Robots 2009, eq. 2): over the relations (i, j), i < j, between every two samples whose
//        TRUE positions lie within max_distance_m of each other (the poses whose scans overlap:
//        successive ones and revisits, where a map duplicates itself), the mean of
//        |trans(delta_ij (-) delta*_ij)|, delta the estimate's relative pose and delta* the
//        truth's: the translational part of Kuemmerle's epsilon as a mean absolute error (m).
// All are NaN when there are too few samples (ATE: 2; RPE, relation error: one pair).
#include <span>

namespace mcb {

struct TimedPose2 {
  double time_s = 0.0, x_m = 0.0, y_m = 0.0, heading_rad = 0.0;
};

// The rigid motion of ATE's alignment (Horn 1987 in 2-D): Apply(p) = R (p - estimate's mean) +
// truth's mean, R the rotation by rotation_rad. The identity when there are fewer than 2 samples.
struct RigidAlignment2 {
  double rotation_rad = 0.0;
  double estimate_mean_x_m = 0.0, estimate_mean_y_m = 0.0;
  double truth_mean_x_m = 0.0, truth_mean_y_m = 0.0;
  // p's position moved, its heading turned by rotation_rad.
  TimedPose2 Apply(const TimedPose2& p) const;
};

RigidAlignment2 AlignTrajectory(std::span<const TimedPose2> truth, std::span<const TimedPose2> estimate);
double AbsoluteTrajectoryRmse(std::span<const TimedPose2> truth, std::span<const TimedPose2> estimate);
double RelativePoseRmse(std::span<const TimedPose2> truth, std::span<const TimedPose2> estimate,
                        double delta_s);
double RelationError(std::span<const TimedPose2> truth, std::span<const TimedPose2> estimate,
                     double max_distance_m);

}  // namespace mcb
