// MRCLAM simulator (the model: mrclam_simulator.h).
#include "mcb/robots/planar/mrclam_simulator.h"

#include <cmath>

#include "mcb/core/angle.h"

namespace mcb {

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
  auto& st = run.steps;
  const VelocityOdometryNoise& q = noise_.odometry;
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
    const double n1 = rng.Normal(), n2 = rng.Normal();
    const double d_meas = d + q.DisplacementSigma(0.0, dt) * n1;
    const double t_meas = turn + q.TurnSigma(0.0, dt) * n2;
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
      const double r_scale = rng.Uniform() < noise_.range_outlier_fraction ? 5.0 : 1.0;
      const double b_scale = rng.Uniform() < noise_.bearing_outlier_fraction ? 5.0 : 1.0;
      const double r_meas =
          std::max(0.05, r + noise_.range_bias_m + r_scale * sr * rng.Normal());
      const double b_meas = WrapAngle(
          b + noise_.bearing_bias_rad + b_scale * noise_.bearing_sigma_rad * rng.Normal());
      z.x_m = r_meas * std::cos(b_meas);
      z.y_m = r_meas * std::sin(b_meas);
      z.heading_rad = 0.0;
    }
  }
  return run;
}

}  // namespace mcb
