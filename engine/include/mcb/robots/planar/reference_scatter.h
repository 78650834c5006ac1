#pragma once
// The recorded reference's own error: how far the SLAM pose scatters about the odometry-smoothed
// path. A recorded run's reference is not truth, so NEES against it mixes the filter's error with
// the reference's; the covariance estimated here is added to the filter's (README "Consistency",
// `nees_ref_*` metrics).
//
// Method (a local rigid fit of odometry to SLAM): odometry is smooth and precise over a few
// seconds, SLAM is not. For every good step k, the good steps j within `half_window_s` of it
// define the rigid transform (phi, t) that lays the odometry onto the SLAM poses there:
//   phi = circular mean of (theta_slam_j - theta_odom_j),  t = mean(p_slam_j - R(phi) p_odom_j).
// The residual of step k, r_k = slam_k - (R(phi) odom_k + t) (heading wrapped), is that step's
// SLAM error about the smoothed path. The mean over n window steps absorbs 1/n of a residual's
// variance, so each residual is scaled by sqrt(n / (n - 1)). The covariance is diagonal, each
// sigma 1.4826 times the median absolute deviation of its residuals about their median (robust:
// the few glitches the cleaning rules miss do not inflate it). It holds the odometry's own
// drift over the window too, so it overstates the reference's error slightly (conservative:
// NEES against it errs low). SLAM error that drifts slowly (over more than the window) is not
// seen: it looks like odometry drift.
#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "mcb/robots/planar/planar_types.h"

namespace mcb {

struct ReferenceScatterOptions {
  double half_window_s = 2.0;  // steps within this time of the centre step form its fit
  int min_window_steps = 5;    // a centre with fewer good steps in its window is skipped
};

struct ReferenceScatter {
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // of (x m, y m, heading rad), diagonal
  std::uint64_t residuals = 0;  // centre steps that contributed; 0: nothing estimated
  std::string rule;             // one line for reports
};

// The scatter of a prepared run (PreparePlanarRun: odometry in the map frame, reference
// classified); only steps with reference_valid count. Fewer than 10 residuals give residuals = 0
// and a zero covariance.
ReferenceScatter EstimateReferenceScatter(const PlanarRun& run, const ReferenceScatterOptions& options);

}  // namespace mcb
