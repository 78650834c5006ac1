// Rao-Blackwellised AR(1) sighting errors per particle (the model: landmark_error_state.h).
#include "mcb/robots/planar/landmark_error_state.h"

#include <algorithm>
#include <cmath>

#include "mcb/core/angle.h"

namespace mcb {

namespace {

// One quantity's terms at a sighting: e = h c + white of variance r_white.
struct ErrorTerms {
  double h = 0.0;        // sigma sqrt(f)
  double r_white = 0.0;  // sigma^2 (1 - f), kept > 0
};

ErrorTerms Terms(double variance, double fraction) {
  const double f = std::clamp(fraction, 0.0, 1.0);
  return {std::sqrt(variance * f), variance * std::max(1.0 - f, 1e-6)};
}

// Decays a unit-variance AR(1) state (mean column, variance) over dt_s.
void Decay(double dt_s, double time_const_s, Eigen::ArrayXd* mean, double* var) {
  const double q = std::exp(-std::max(dt_s, 0.0) / std::max(time_const_s, 1e-9));
  *mean *= q;
  *var = q * q * *var + (1.0 - q * q);
}

}  // namespace

LandmarkErrorState::Landmark& LandmarkErrorState::Prepare(const SightingCorrelation& c, int id,
                                                          double time_s, Eigen::Index n) {
  auto it = std::find_if(landmarks_.begin(), landmarks_.end(),
                         [id](const Landmark& l) { return l.id == id; });
  if (it == landmarks_.end()) {
    Landmark l;
    l.id = id;
    l.time_s = time_s;
    l.mean_range.setZero(n);
    l.mean_bearing.setZero(n);
    landmarks_.push_back(std::move(l));
    return landmarks_.back();
  }
  if (it->mean_range.size() != n) {  // the set was resized (adaptive N): start afresh
    it->mean_range.setZero(n);
    it->mean_bearing.setZero(n);
    it->var_range = it->var_bearing = 1.0;
  }
  const double dt_s = time_s - it->time_s;
  Decay(dt_s, c.range_time_s, &it->mean_range, &it->var_range);
  Decay(dt_s, c.bearing_time_s, &it->mean_bearing, &it->var_bearing);
  it->time_s = time_s;
  return *it;
}

SightingCounts LandmarkErrorState::Weigh(const BeaconSensorParams& prm, const BeaconMap& map,
                                         const Pose2& cam, const BeaconSighting* sightings,
                                         int count, double time_s, const Eigen::ArrayXd& hc,
                                         const Eigen::ArrayXd& hs, PlanarParticles& p,
                                         SensorScratch& s) {
  SightingCounts counts;
  const Eigen::Index n = p.size();
  s.Resize(n);
  s.step_loglik.setZero();
  int first = 0, last = count;
  if (prm.weighting == SightingWeighting::kClosest && count > 1) {
    const int best = ClosestUsableSighting(prm, map, sightings, count);
    counts.rejected = best < 0 ? count : count - 1;
    if (best < 0) return counts;
    first = best;
    last = best + 1;
  }
  const double cam_cos = std::cos(cam.heading_rad), cam_sin = std::sin(cam.heading_rad);
  for (int k = first; k < last; ++k) {
    const BeaconSighting& z = sightings[k];
    const Beacon* b = UsableBeacon(prm, map, z);
    if (b == nullptr) {
      ++counts.rejected;
      continue;
    }
    const double r_obs = SightingRange(z);
    const double range_m = r_obs - prm.range_bias_m;
    const double bearing_rad = std::atan2(z.y_m, z.x_m) - prm.bearing_bias_rad;
    const ErrorTerms tr = Terms(prm.RangeVariance(r_obs), prm.correlation.range_fraction);
    const ErrorTerms tb = Terms(prm.BearingVariance(r_obs), prm.correlation.bearing_fraction);
    Landmark& l = Prepare(prm.correlation, z.id, time_s, n);
    const double s_r = tr.h * tr.h * l.var_range + tr.r_white;
    const double s_b = tb.h * tb.h * l.var_bearing + tb.r_white;
    const double gain_r = l.var_range * tr.h / s_r, gain_b = l.var_bearing * tb.h / s_b;
    bool any_above_floor = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double c = hc[i], sn = hs[i];
      const double cam_x = p.x_m[i] + cam.x_m * c - cam.y_m * sn;
      const double cam_y = p.y_m[i] + cam.x_m * sn + cam.y_m * c;
      const double ch = c * cam_cos - sn * cam_sin, sh = sn * cam_cos + c * cam_sin;
      const double dx = b->pose.x_m - cam_x, dy = b->pose.y_m - cam_y;
      const double rel_x = ch * dx + sh * dy, rel_y = -sh * dx + ch * dy;
      const double nu_r = range_m - std::sqrt(dx * dx + dy * dy) - tr.h * l.mean_range[i];
      const double nu_b =
          WrapAngle(bearing_rad - std::atan2(rel_y, rel_x) - tb.h * l.mean_bearing[i]);
      const double ll = -0.5 * (nu_r * nu_r / s_r + nu_b * nu_b / s_b);
      if (ll > prm.loglik_floor) {
        any_above_floor = true;
        l.mean_range[i] += gain_r * nu_r;
        l.mean_bearing[i] += gain_b * nu_b;
      }
      s.step_loglik[i] += std::max(ll, prm.loglik_floor);
    }
    l.var_range *= 1.0 - gain_r * tr.h;
    l.var_bearing *= 1.0 - gain_b * tb.h;
    ++counts.weighed;
    if (any_above_floor) {
      ++counts.used;
    } else {
      ++counts.rejected;
    }
  }
  if (counts.weighed > 0) p.log_weight += s.step_loglik;
  return counts;
}

void LandmarkErrorState::Gather(const std::vector<int>& ancestors) {
  const auto n = static_cast<Eigen::Index>(ancestors.size());
  for (Landmark& l : landmarks_) {
    for (Eigen::ArrayXd* col : {&l.mean_range, &l.mean_bearing}) {
      gather_scratch_.resize(n);
      for (Eigen::Index k = 0; k < n; ++k)
        gather_scratch_[k] = (*col)[ancestors[static_cast<std::size_t>(k)]];
      col->swap(gather_scratch_);
    }
  }
}

const LandmarkErrorState::Landmark* LandmarkErrorState::Find(int id) const {
  auto it = std::find_if(landmarks_.begin(), landmarks_.end(),
                         [id](const Landmark& l) { return l.id == id; });
  return it == landmarks_.end() ? nullptr : &*it;
}

double LandmarkErrorState::RangeVariance(int id) const {
  const Landmark* l = Find(id);
  return l == nullptr ? 1.0 : l->var_range;
}

double LandmarkErrorState::BearingVariance(int id) const {
  const Landmark* l = Find(id);
  return l == nullptr ? 1.0 : l->var_bearing;
}

double LandmarkErrorState::RangeMean(int id, Eigen::Index particle) const {
  const Landmark* l = Find(id);
  return l == nullptr ? 0.0 : l->mean_range[particle];
}

}  // namespace mcb
