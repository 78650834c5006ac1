// Camera-offset calibration: Gauss-Newton with IRLS Huber weights (Huber, "Robust estimation of
// a location parameter", 1964; Nocedal & Wright, Numerical Optimization, 10.3 for Gauss-Newton).
// Jacobians by central differences (3 parameters; cost is negligible).
#include "mcb/robots/planar/camera_offset.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "mcb/core/angle.h"

namespace mcb {
namespace {

struct Use {
  Pose2 reference;
  BeaconSighting z;
  Pose2 beacon;
};

std::vector<Use> Usable(const PlanarRun& run, const BeaconMap& map, std::size_t* unknown) {
  std::vector<Use> out;
  *unknown = 0;
  for (const auto& s : run.steps) {
    if (!s.reference_valid) continue;
    for (std::uint32_t i = 0; i < s.sighting_count; ++i) {
      const BeaconSighting& z = run.sightings[s.first_sighting + i];
      const Beacon* b = map.Find(z.id);
      if (b == nullptr) {
        ++*unknown;
        continue;
      }
      out.push_back({s.reference, z, b->pose});
    }
  }
  return out;
}

Eigen::Vector3d Residual(const Use& u, const Eigen::Vector3d& c, const CameraOffsetOptions& o) {
  const Pose2 cam{c[0], c[1], c[2]};
  const Pose2 pred = Compose(Compose(u.reference, cam), {u.z.x_m, u.z.y_m, u.z.heading_rad});
  const double w = o.use_orientation ? o.heading_weight_m_per_rad : 0.0;
  return {pred.x_m - u.beacon.x_m, pred.y_m - u.beacon.y_m,
          w * AngleDiff(pred.heading_rad, u.beacon.heading_rad)};
}

// The upper of the two middle values for an even size (empty -> 0).
double UpperMedian(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

void Moments(const std::vector<double>& e, double* mean, double* rms, double* robust) {
  if (e.empty()) return;
  double s = 0.0, s2 = 0.0;
  for (double x : e) {
    s += x;
    s2 += x * x;
  }
  *mean = s / static_cast<double>(e.size());
  *rms = std::sqrt(s2 / static_cast<double>(e.size()));
  const double med = UpperMedian(e);
  std::vector<double> dev(e.size());
  for (std::size_t i = 0; i < e.size(); ++i) dev[i] = std::abs(e[i] - med);
  *robust = 1.4826 * UpperMedian(dev);
}

}  // namespace

SightingResidualStats SightingResiduals(const PlanarRun& run, const BeaconMap& map,
                                        const Pose2& camera_in_base) {
  std::size_t unknown = 0;
  const std::vector<Use> uses = Usable(run, map, &unknown);
  SightingResidualStats st;
  st.n = uses.size();
  std::vector<double> er, eb, et;
  double map_sq = 0.0;
  for (const auto& u : uses) {
    const Pose2 cam_pose = Compose(u.reference, camera_in_base);
    const Pose2 rel = Between(cam_pose, u.beacon);  // predicted sighting
    er.push_back(std::hypot(u.z.x_m, u.z.y_m) - std::hypot(rel.x_m, rel.y_m));
    eb.push_back(AngleDiff(std::atan2(u.z.y_m, u.z.x_m), std::atan2(rel.y_m, rel.x_m)));
    et.push_back(AngleDiff(u.z.heading_rad, rel.heading_rad));
    const Pose2 pred = Compose(cam_pose, {u.z.x_m, u.z.y_m, u.z.heading_rad});
    map_sq += std::pow(pred.x_m - u.beacon.x_m, 2) + std::pow(pred.y_m - u.beacon.y_m, 2);
  }
  Moments(er, &st.range_mean_m, &st.range_rms_m, &st.range_robust_sigma_m);
  Moments(eb, &st.bearing_mean_rad, &st.bearing_rms_rad, &st.bearing_robust_sigma_rad);
  Moments(et, &st.orientation_mean_rad, &st.orientation_rms_rad, &st.orientation_robust_sigma_rad);
  if (!uses.empty()) st.map_position_rms_m = std::sqrt(map_sq / static_cast<double>(uses.size()));
  return st;
}

CameraOffsetFit EstimateCameraOffset(const PlanarRun& run, const BeaconMap& map,
                                     const CameraOffsetOptions& o) {
  CameraOffsetFit fit;
  const std::vector<Use> uses = Usable(run, map, &fit.sightings_unknown_beacon);
  fit.sightings_used = uses.size();
  fit.zero_offset = SightingResiduals(run, map, Pose2{});
  if (uses.size() < 3) {
    fit.fitted = fit.zero_offset;
    return fit;
  }
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  constexpr double kStep = 1e-6;
  for (fit.iterations = 1; fit.iterations <= o.max_iterations; ++fit.iterations) {
    Eigen::Matrix3d JtWJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d JtWr = Eigen::Vector3d::Zero();
    fit.inliers = 0;
    for (const auto& u : uses) {
      const Eigen::Vector3d r = Residual(u, c, o);
      Eigen::Matrix3d J_r_c;
      for (int j = 0; j < 3; ++j) {
        Eigen::Vector3d cp = c, cm = c;
        cp[j] += kStep;
        cm[j] -= kStep;
        J_r_c.col(j) = (Residual(u, cp, o) - Residual(u, cm, o)) / (2.0 * kStep);
      }
      const double norm = r.norm();
      const double w = norm <= o.huber_m ? 1.0 : o.huber_m / norm;  // Huber IRLS weight
      fit.inliers += norm <= o.huber_m;
      JtWJ += w * J_r_c.transpose() * J_r_c;
      JtWr += w * J_r_c.transpose() * r;
    }
    const Eigen::Vector3d delta = -JtWJ.ldlt().solve(JtWr);
    c += delta;
    c[2] = WrapAngle(c[2]);
    if (delta.norm() < 1e-9) {
      fit.converged = true;
      break;
    }
  }
  fit.iterations = std::min(fit.iterations, o.max_iterations);
  fit.camera_in_base = {c[0], c[1], c[2]};
  fit.fitted = SightingResiduals(run, map, fit.camera_in_base);
  return fit;
}

}  // namespace mcb
