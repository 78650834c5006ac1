// MRCLAM simulator (the model: mrclam_simulator.h).
#include "mcb/robots/planar/mrclam_simulator.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "mcb/core/angle.h"

namespace mcb {
namespace {

// A landmark's correlated error state, in units of its sigma (unit variance).
struct LandmarkError {
  int id = 0;
  bool seen = false;
  double time_s = 0.0, range = 0.0, bearing = 0.0;
};

LandmarkError& ErrorOf(std::vector<LandmarkError>* errors, int id) {
  for (LandmarkError& e : *errors)
    if (e.id == id) return e;
  errors->push_back(LandmarkError{id});
  return errors->back();
}

}  // namespace

MrclamSimulator::MrclamSimulator(const PlanarRun& recorded, const BeaconMap& map,
                                 const MrclamNoiseFit& noise)
    : template_(recorded), map_(map), noise_(noise) {
  auto& st = template_.steps;
  std::size_t last_valid = st.size();  // none yet
  for (std::size_t k = 0; k < st.size(); ++k) {
    if (!st[k].reference_valid) continue;
    if (last_valid == st.size()) {
      for (std::size_t j = 0; j < k; ++j) st[j].reference = st[k].reference;  // hold at the start
    } else if (k > last_valid + 1) {
      const Pose2 a = st[last_valid].reference, b = st[k].reference;
      const double ta = st[last_valid].time_s, tb = st[k].time_s;
      for (std::size_t j = last_valid + 1; j < k; ++j) {
        const double u = (st[j].time_s - ta) / (tb - ta);
        st[j].reference = {a.x_m + u * (b.x_m - a.x_m), a.y_m + u * (b.y_m - a.y_m),
                           WrapAngle(a.heading_rad + u * AngleDiff(b.heading_rad, a.heading_rad))};
      }
    }
    last_valid = k;
  }
  if (last_valid < st.size())
    for (std::size_t j = last_valid + 1; j < st.size(); ++j) st[j].reference = st[last_valid].reference;
  for (auto& s : st) s.reference_valid = last_valid < st.size();
  template_.reference_rule = "simulated: the recorded Vicon path (gaps interpolated) is the truth";
}

PlanarRun MrclamSimulator::Generate(Rng& rng) const {
  PlanarRun run = template_;
  std::vector<LandmarkError> errors;  // per landmark sighted so far
  auto& st = run.steps;
  const VelocityOdometryNoise& q = noise_.odometry;
  const OdometryCorrelation& oc = noise_.odometry_correlation;
  const double ff = std::clamp(oc.forward_fraction, 0.0, 1.0);
  const double tf = std::clamp(oc.turn_fraction, 0.0, 1.0);
  const double window_s = std::max(noise_.odometry_window_s, 1e-3);
  double slow_fwd = 0.0, slow_turn = 0.0;  // unit-variance Gauss-Markov states
  for (std::size_t k = 0; k < st.size(); ++k) {
    PlanarStep& s = st[k];
    if (k + 1 == st.size()) {
      s.odom_v_mps = s.v_cmd_mps = 0.0;
      s.odom_w_radps = s.w_cmd_radps = 0.0;
      break;
    }
    const Pose2& a = s.reference;
    const Pose2& b = st[k + 1].reference;
    const double dt = st[k + 1].time_s - s.time_s;
    const double turn = AngleDiff(b.heading_rad, a.heading_rad), hm = a.heading_rad + 0.5 * turn;
    const double d = std::cos(hm) * (b.x_m - a.x_m) + std::sin(hm) * (b.y_m - a.y_m);
    if (!(dt > 0.0) || !(q.v_scale > 0.0) || !(q.w_scale > 0.0)) {
      s.odom_v_mps = s.v_cmd_mps = 0.0;
      s.odom_w_radps = s.w_cmd_radps = 0.0;
      continue;
    }
    const double n1 = rng.Normal(), n2 = rng.Normal(), n3 = rng.Normal(), n4 = rng.Normal();
    if (k == 0) {
      slow_fwd = n3;
      slow_turn = n4;
    } else {
      const double af = std::exp(-dt / oc.forward_time_s), at = std::exp(-dt / oc.turn_time_s);
      slow_fwd = af * slow_fwd + std::sqrt(1.0 - af * af) * n3;
      slow_turn = at * slow_turn + std::sqrt(1.0 - at * at) * n4;
    }
    // White part plus the slow part, a rate whose integral over a window_s window has the
    // fraction of the window's variance the fit found to repeat between windows.
    const double d_meas = d + std::sqrt(1.0 - ff) * q.DisplacementSigma(0.0, dt) * n1 +
                          std::sqrt(ff * q.q_v_m2ps / window_s) * dt * slow_fwd;
    const double t_meas = turn + std::sqrt(1.0 - tf) * q.TurnSigma(0.0, dt) * n2 +
                          std::sqrt(tf * q.q_w_rad2ps / window_s) * dt * slow_turn;
    // The filters' model inverted: the turn rate first, then the speed that gives d_meas.
    const double t_odo = t_meas - q.turn_per_m * d_meas;
    const double lost = q.forward_per_rad * std::abs(t_odo);
    const double d_odo = d_meas > 0.0 ? d_meas - lost : d_meas < 0.0 ? d_meas + lost : 0.0;
    s.odom_v_mps = s.v_cmd_mps = d_odo / (q.v_scale * dt);
    s.odom_w_radps = s.w_cmd_radps = t_odo / (q.w_scale * dt);
  }
  for (std::size_t k = 0; k < st.size(); ++k) {
    PlanarStep& s = st[k];
    if (k == 0) {
      s.odom = s.reference;
    } else {
      const PlanarStep& p = st[k - 1];
      const double dt = s.time_s - p.time_s, d = p.odom_v_mps * dt, turn = p.odom_w_radps * dt;
      s.odom = Compose(p.odom, {d * std::cos(0.5 * turn), d * std::sin(0.5 * turn), turn});
    }
    for (std::uint32_t j = 0; j < s.sighting_count; ++j) {
      BeaconSighting& z = run.sightings[s.first_sighting + j];
      const Beacon* beacon = map_.Find(z.id);
      if (beacon == nullptr) continue;
      const double dx = beacon->pose.x_m - s.reference.x_m, dy = beacon->pose.y_m - s.reference.y_m;
      const double r = std::hypot(dx, dy);
      const double b = AngleDiff(std::atan2(dy, dx), s.reference.heading_rad);
      const double sr = noise_.range_sigma_per_m * std::max(r, 1.0);
      const double sb = noise_.bearing_sigma_rad;
      // Draws in a fixed order per sighting (whatever the landmark's history), so a trial's
      // world is the same whichever sightings carry correlation.
      const double u_r = rng.Uniform(), u_b = rng.Uniform();
      const double n_r = rng.Normal(), n_b = rng.Normal();
      const double m_r = rng.Normal(), m_b = rng.Normal();
      LandmarkError& c = ErrorOf(&errors, z.id);
      const SightingCorrelation& sc = noise_.correlation;
      const double rf = std::clamp(sc.range_fraction, 0.0, 1.0);
      const double bf = std::clamp(sc.bearing_fraction, 0.0, 1.0);
      if (!c.seen) {
        c.range = m_r;
        c.bearing = m_b;
      } else {
        const double dt = std::max(s.time_s - c.time_s, 0.0);
        const double qr = std::exp(-dt / sc.range_time_s), qb = std::exp(-dt / sc.bearing_time_s);
        c.range = qr * c.range + std::sqrt(1.0 - qr * qr) * m_r;
        c.bearing = qb * c.bearing + std::sqrt(1.0 - qb * qb) * m_b;
      }
      c.seen = true;
      c.time_s = s.time_s;
      // An outlier (the heavy tail) is an independent draw 5 sigma wide; else the core error,
      // the landmark's AR(1) part plus a white part.
      const double e_r = u_r < noise_.range_outlier_fraction
                             ? 5.0 * sr * n_r
                             : sr * (std::sqrt(rf) * c.range + std::sqrt(1.0 - rf) * n_r);
      const double e_b = u_b < noise_.bearing_outlier_fraction
                             ? 5.0 * sb * n_b
                             : sb * (std::sqrt(bf) * c.bearing + std::sqrt(1.0 - bf) * n_b);
      const double r_meas = std::max(0.05, r + noise_.range_bias_m + e_r);
      const double b_meas = WrapAngle(b + noise_.bearing_bias_rad + e_b);
      z.x_m = r_meas * std::cos(b_meas);
      z.y_m = r_meas * std::sin(b_meas);
      z.heading_rad = 0.0;
    }
  }
  return run;
}

}  // namespace mcb
