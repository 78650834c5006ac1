// The camera's range calibration as a state shared by the particles (camera_range_state.h).
#include "mcb/robots/planar/camera_range_state.h"

#include <algorithm>
#include <cmath>

namespace mcb {

void CameraRangeState::Reset(const CameraRangeModel& model) {
  model_ = model;
  mean_.setZero();
  cov_.setIdentity();
  time_s_ = 0.0;
  started_ = false;
}

Eigen::Vector2d CameraRangeState::H(double r_obs) const {
  return {model_.offset_sigma_m, model_.scale_sigma * (r_obs - model_.centre_m)};
}

double CameraRangeState::Correction(double r_obs) const { return H(r_obs).dot(mean_); }

void CameraRangeState::CorrectAndUpdate(const BeaconSensorParams& prm, const BeaconMap& map,
                                        const Pose2& cam, double time_s,
                                        const PlanarParticles& p, const Eigen::ArrayXd& weights,
                                        const Eigen::ArrayXd& hc, const Eigen::ArrayXd& hs,
                                        BeaconSighting* sightings, int count,
                                        VarianceFactors* factors) {
  if (!model_.Enabled()) return;
  if (started_ && model_.time_s > 0.0) {  // the AR(1)s decay to this step
    const double q = std::exp(-std::max(time_s - time_s_, 0.0) / model_.time_s);
    mean_ *= q;
    cov_ = q * q * cov_ + (1.0 - q * q) * Eigen::Matrix2d::Identity();
  }
  started_ = true;
  time_s_ = time_s;
  const Eigen::Index n = p.size();
  const bool weighted = weights.size() == n;
  for (int k = 0; k < count; ++k) {
    BeaconSighting& z = sightings[k];
    const Beacon* b = UsableBeacon(prm, map, z);
    if (b == nullptr) continue;
    const double r_obs = SightingRange(z);
    const Eigen::Vector2d h = H(r_obs);
    const double r_used = std::max(r_obs - h.dot(mean_), 1e-3);
    const double state_var = h.dot(cov_ * h);
    // The particles' predicted range of the beacon: weighted mean and variance.
    double sum = 0.0, sum_sq = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double c = hc[i], s = hs[i];
      const double dx = b->pose.x_m - (p.x_m[i] + cam.x_m * c - cam.y_m * s);
      const double dy = b->pose.y_m - (p.y_m[i] + cam.x_m * s + cam.y_m * c);
      const double r = std::sqrt(dx * dx + dy * dy);
      const double w = weighted ? weights[i] : 1.0 / static_cast<double>(n);
      sum += w * r;
      sum_sq += w * r * r;
    }
    const double pose_var = std::max(sum_sq - sum * sum, 0.0);
    const double noise_var = prm.RangeVariance(r_used) * factors[k].range;
    // The sighting as the filter weighs it: range corrected, variance widened.
    factors[k].range += state_var / std::max(prm.RangeVariance(r_used), 1e-12);
    z.x_m *= r_used / r_obs;
    z.y_m *= r_used / r_obs;
    const double nu = r_used - prm.range_bias_m - sum;
    const double s_total = state_var + noise_var + pose_var;
    // An outlier (beyond 3 sigma of the innovation) leaves the state alone (the heavy tail).
    if (nu * nu > 9.0 * s_total) continue;
    const Eigen::Vector2d gain = cov_ * h / s_total;
    mean_ += gain * nu;
    cov_ -= gain * (h.transpose() * cov_);
    cov_ = 0.5 * (cov_ + cov_.transpose());
  }
}

}  // namespace mcb
