// Range-bearing beacon likelihood (Thrun, Burgard & Fox, Probabilistic Robotics, Table 6.4,
// landmark_model_known_correspondence), with the bearing and orientation terms in von Mises form
// (Mardia & Jupp, Directional Statistics, 2000, Sec. 3.5: kappa ~ 1 / sigma^2) and a robust floor
// on each sighting's log-likelihood (a mixture with a uniform outlier density, Thrun Sec. 6.3).
#include "mcb/filters/beacon_sensor_model.h"

#include <algorithm>
#include <cmath>

namespace mcb {

void SensorScratch::Resize(Eigen::Index n) {
  cam_x.resize(n);
  cam_y.resize(n);
  cam_cos.resize(n);
  cam_sin.resize(n);
  step_loglik.resize(n);
}

SightingCounts WeighSightings(const BeaconSensorParams& prm, const BeaconMap& map,
                              const Pose2& cam, const BeaconSighting* sightings, int count,
                              const Eigen::ArrayXd& hc, const Eigen::ArrayXd& hs,
                              PlanarParticles& p, SensorScratch& s) {
  SightingCounts counts;
  const Eigen::Index n = p.size();
  s.Resize(n);
  s.step_loglik.setZero();
  if (count <= 0) return counts;

  // Which sightings take part.
  int first = 0, last = count;  // [first, last)
  if (prm.weighting == SightingWeighting::kClosest && count > 1) {
    int best = -1;
    double best_r = INFINITY;
    for (int k = 0; k < count; ++k) {
      const double r = SightingRange(sightings[k]);
      if (map.Find(sightings[k].id) != nullptr && r <= prm.max_range_m && r < best_r) {
        best_r = r;
        best = k;
      }
    }
    counts.rejected = best < 0 ? count : count - 1;
    if (best < 0) return counts;
    first = best;
    last = best + 1;
  }

  bool have_camera = false;
  for (int k = first; k < last; ++k) {
    const BeaconSighting& z = sightings[k];
    const Beacon* b = map.Find(z.id);
    const double r_obs = SightingRange(z);
    if (b == nullptr || !(r_obs > 1e-6) || r_obs > prm.max_range_m) {
      ++counts.rejected;
      continue;
    }
    if (!have_camera) {
      // Camera pose of every particle: p (+) camera_in_base. cos/sin computed once per step.
      s.cam_x = p.x_m + cam.x_m * hc - cam.y_m * hs;
      s.cam_y = p.y_m + cam.x_m * hs + cam.y_m * hc;
      const double ct = std::cos(cam.heading_rad), st = std::sin(cam.heading_rad);
      s.cam_cos = hc * ct - hs * st;  // cos(heading + camera heading)
      s.cam_sin = hs * ct + hc * st;
      have_camera = true;
    }
    const double g = prm.sigma_grows_with_range ? std::max(r_obs, prm.sigma_min_range_m) : 1.0;
    const double inv_var_r = 1.0 / (prm.range_sigma_m * prm.range_sigma_m * g * g);
    const double kappa_b = 1.0 / (prm.bearing_sigma_rad * prm.bearing_sigma_rad * g * g);
    const double kappa_t =
        prm.use_orientation ? 1.0 / (prm.heading_sigma_rad * prm.heading_sigma_rad * g * g) : 0.0;
    // Observed direction as a unit vector in the camera frame.
    const double ux = z.x_m / r_obs, uy = z.y_m / r_obs;
    // Orientation: e_t = z.heading - (b.heading - cam_heading) = cam_heading + d.
    const double d = z.heading_rad - b->pose.heading_rad;
    const double cd = std::cos(d), sd = std::sin(d);
    const double bx = b->pose.x_m, by = b->pose.y_m;
    const double floor = prm.loglik_floor;
    double best = -INFINITY;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double dx = bx - s.cam_x[i], dy = by - s.cam_y[i];
      const double c = s.cam_cos[i], sn = s.cam_sin[i];
      // Beacon position in the particle's camera frame.
      const double rel_x = c * dx + sn * dy, rel_y = -sn * dx + c * dy;
      const double r_pred = std::sqrt(dx * dx + dy * dy);
      const double cos_eb = (rel_x * ux + rel_y * uy) / std::max(r_pred, 1e-9);
      const double er = r_obs - r_pred;
      const double cos_et = c * cd - sn * sd;
      double ll = -0.5 * er * er * inv_var_r + kappa_b * (cos_eb - 1.0) + kappa_t * (cos_et - 1.0);
      best = std::max(best, ll);
      ll = std::max(ll, floor);
      s.step_loglik[i] += ll;
    }
    ++counts.weighed;
    if (best <= floor) {
      ++counts.rejected;
    } else {
      ++counts.used;
    }
  }
  p.log_weight += s.step_loglik;
  return counts;
}

}  // namespace mcb
