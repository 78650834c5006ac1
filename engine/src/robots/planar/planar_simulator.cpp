// Planar simulator. Odometry noise: sample_motion_model_odometry, Thrun, Burgard, Fox,
// Probabilistic Robotics (2005), Table 5.6, applied to the truth's increments (here the truth is
// given and the odometry is drawn, the reverse of the filter's use). Sightings: range-bearing
// with range-dependent sigma (DESIGN.md: variance grows about with distance squared).
#include "mcb/robots/planar/planar_simulator.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "mcb/core/angle.h"
#include "mcb/robots/planar/odometry_increment.h"

namespace mcb {

void ApplyPathJump(const PlanarEvent& e, std::vector<Pose2>* path) {
  const std::size_t n = path->size();
  if (e.step >= n) return;
  const std::size_t k0 = static_cast<std::size_t>(e.step);
  if (e.to_step >= 0) {
    const std::vector<Pose2> orig = *path;
    for (std::size_t k = k0; k < n; ++k)
      (*path)[k] = orig[std::min(n - 1, static_cast<std::size_t>(e.to_step) + (k - k0))];
    return;
  }
  const Pose2 at = (*path)[k0];
  const Pose2 moved{at.x_m + e.dx_m, at.y_m + e.dy_m, WrapAngle(at.heading_rad + e.dheading_rad)};
  for (std::size_t k = k0; k < n; ++k) (*path)[k] = Compose(moved, Between(at, (*path)[k]));
}

void ApplyOdometryJump(const PlanarEvent& e, PlanarRun* run) {
  std::vector<Pose2> odom(run->steps.size());
  for (std::size_t k = 0; k < odom.size(); ++k) odom[k] = run->steps[k].odom;
  PlanarEvent shift = e;
  shift.to_step = -1;
  ApplyPathJump(shift, &odom);
  for (std::size_t k = 0; k < odom.size(); ++k) run->steps[k].odom = odom[k];
}

std::vector<Pose2> SmoothTruthPath(const PlanarRun& run, int h) {
  const std::size_t n = run.steps.size();
  std::vector<Pose2> out(n);
  if (h <= 0) {
    for (std::size_t k = 0; k < n; ++k) out[k] = run.steps[k].reference;
    return out;
  }
  // The odometry path q is the recorded odometry itself (every step keeps its direction, as the
  // filters decompose it), and the motion clock counts the steps that drive (kDrivingStepM or
  // more): the correction is held on shorter ones.
  std::vector<Pose2> q(n);
  std::vector<std::size_t> clock(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    q[k] = run.steps[k].odom;
    if (k == 0) continue;
    const Pose2 d = Between(run.steps[k - 1].odom, run.steps[k].odom);
    clock[k] = clock[k - 1] + (std::hypot(d.x_m, d.y_m) >= kDrivingStepM ? 1 : 0);
  }
  // Map-frame correction of each step (the reference = c_j (+) q_j), averaged over the steps
  // whose clock is within h of step k's (positions averaged, headings by circular mean).
  std::vector<Pose2> c(n);
  for (std::size_t k = 0; k < n; ++k) c[k] = Compose(run.steps[k].reference, Inverse(q[k]));
  const auto span = static_cast<std::size_t>(h);
  std::size_t lo = 0, hi = 0;  // window [lo, hi)
  double sx = 0.0, sy = 0.0, ss = 0.0, sc = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    while (hi < n && clock[hi] <= clock[k] + span) {
      sx += c[hi].x_m;
      sy += c[hi].y_m;
      ss += std::sin(c[hi].heading_rad);
      sc += std::cos(c[hi].heading_rad);
      ++hi;
    }
    while (clock[lo] + span < clock[k]) {
      sx -= c[lo].x_m;
      sy -= c[lo].y_m;
      ss -= std::sin(c[lo].heading_rad);
      sc -= std::cos(c[lo].heading_rad);
      ++lo;
    }
    const double m = static_cast<double>(hi - lo);
    out[k] = Compose(Pose2{sx / m, sy / m, std::atan2(ss, sc)}, q[k]);
  }
  return out;
}

PlanarSimulator::PlanarSimulator(const PlanarRun& path, BeaconMap beacons, PlanarNoiseModel model,
                                 Pose2 camera_in_base, std::vector<PlanarEvent> events,
                                 int smooth_steps)
    : beacons_(std::move(beacons)),
      model_(std::move(model)),
      camera_in_base_(camera_in_base),
      events_(std::move(events)) {
  const std::size_t n = path.steps.size();
  truth_ = SmoothTruthPath(path, smooth_steps);
  for (std::size_t k = 0; k < n; ++k) {
    time_s_.push_back(path.steps[k].time_s);
    v_cmd_mps_.push_back(path.steps[k].v_cmd_mps);
    w_cmd_radps_.push_back(path.steps[k].w_cmd_radps);
  }
  // The increments odometry sees: those of the (kidnapped) truth, except at a kidnap step,
  // where odometry sees the motion the robot would have made without it.
  const std::vector<Pose2> original = truth_;
  for (const auto& e : events_)
    if (e.type == PlanarEvent::Type::kKidnap) ApplyPathJump(e, &truth_);
  increments_.assign(n, Pose2{});
  for (std::size_t k = 1; k < n; ++k) increments_[k] = Between(truth_[k - 1], truth_[k]);
  for (const auto& e : events_) {
    if (e.type == PlanarEvent::Type::kKidnap && e.step >= 1 && e.step < n) {
      const auto k = static_cast<std::size_t>(e.step);
      increments_[k] = Between(original[k - 1], original[k]);
    }
  }
}

std::uint64_t PlanarSimulator::FirstKidnapStep() const {
  std::uint64_t first = truth_.size();
  for (const auto& e : events_)
    if (e.type == PlanarEvent::Type::kKidnap) first = std::min(first, e.step);
  return first;
}

PlanarRun PlanarSimulator::Generate(Rng& world) const {
  const PlanarNoiseModel& m = model_;
  const std::size_t n = truth_.size();
  PlanarRun run;
  run.steps.resize(n);
  run.reference_rule = "simulated: the truth is known at every step";
  Pose2 odom = n > 0 ? truth_[0] : Pose2{};
  for (std::size_t k = 0; k < n; ++k) {
    PlanarStep& s = run.steps[k];
    s.time_s = time_s_[k];
    s.v_cmd_mps = v_cmd_mps_[k];
    s.w_cmd_radps = w_cmd_radps_[k];
    s.reference = truth_[k];
    s.reference_valid = true;
    // Odometry: three normals per step, always drawn (streams stay aligned across sweeps).
    double z[3];
    world.FillNormal(z, 3);
    if (k > 0) {
      // The truth's step decomposed as the filters decompose a reading (DecomposeOdometry: the
      // direction of any step longer than 1e-9 m is kept), scaled by the bias to what the
      // odometry reports, and the noise evaluated there, at the reported increment, as the fit
      // regresses it (planar_noise_fit.cpp) and the filters evaluate it (at the reading).
      const OdometryIncrement u = DecomposeOdometry(Pose2{}, increments_[k]);
      OdometryIncrement seen{(1.0 + m.rotation_bias) * u.rot1_rad,
                             (1.0 + m.translation_bias) * u.trans_m,
                             (1.0 + m.rotation_bias) * u.rot2_rad};
      const double r1 = seen.rot1_rad * seen.rot1_rad, r2 = seen.rot2_rad * seen.rot2_rad;
      const double t2 = seen.trans_m * seen.trans_m;
      seen.rot1_rad += std::sqrt(m.alpha1 * r1 + m.alpha2 * t2) * z[0];
      seen.trans_m += std::sqrt(m.alpha3 * t2 + m.alpha4 * (r1 + r2)) * z[1];
      seen.rot2_rad += std::sqrt(m.alpha1 * r2 + m.alpha2 * t2) * z[2];
      odom = Compose(odom, RecomposeRelativeMotion(seen));
    }
    s.odom = odom;
    // Sightings: seven numbers per (step, beacon), always drawn.
    s.first_sighting = static_cast<std::uint32_t>(run.sightings.size());
    const Pose2 cam = Compose(truth_[k], camera_in_base_);
    for (const Beacon& b : beacons_.beacons) {
      double d[7];
      world.FillUniform(d, 2);
      world.FillNormal(d + 2, 3);
      world.FillUniform(d + 5, 2);
      const Pose2 rel = Between(cam, b.pose);
      const double r = std::hypot(rel.x_m, rel.y_m);
      const double bearing = std::atan2(rel.y_m, rel.x_m);
      if (bearing < m.bearing_min_rad || bearing > m.bearing_max_rad) continue;
      if (!(d[0] < m.DetectionRate(r))) continue;  // 0 outside the range limits
      double r_seen = r + m.range_bias_m + m.range_sigma.At(r) * d[2];
      double b_seen = bearing + m.bearing_sigma.At(r) * d[3];
      const double t_seen = rel.heading_rad + m.orientation_sigma.At(r) * d[4];
      if (d[1] < m.outlier_rate) {
        r_seen += (2.0 * d[5] - 1.0) * m.outlier_range_m;
        b_seen += (2.0 * d[6] - 1.0) * m.outlier_bearing_rad;
      }
      r_seen = std::max(0.0, r_seen);
      run.sightings.push_back(BeaconSighting{b.id, r_seen * std::cos(b_seen),
                                             r_seen * std::sin(b_seen), WrapAngle(t_seen)});
      ++s.sighting_count;
    }
  }
  for (const auto& e : events_)
    if (e.type == PlanarEvent::Type::kOdometryJump) ApplyOdometryJump(e, &run);
  return run;
}

}  // namespace mcb
