// MRCLAM recording -> PlanarRun (the rules: mrclam_run.h).
#include "mcb/robots/planar/mrclam_run.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mcb/core/angle.h"

namespace mcb {

std::optional<Pose2> InterpolateTruth(const std::vector<MrclamTruthRow>& truth, double t,
                                      double max_gap_s) {
  if (truth.empty() || t < truth.front().time_s || t > truth.back().time_s) return std::nullopt;
  auto hi = std::lower_bound(truth.begin(), truth.end(), t,
                             [](const MrclamTruthRow& r, double v) { return r.time_s < v; });
  if (hi->time_s == t) return Pose2{hi->x_m, hi->y_m, WrapAngle(hi->heading_rad)};
  const MrclamTruthRow& b = *hi;
  const MrclamTruthRow& a = *(hi - 1);
  if (!(b.time_s - a.time_s <= max_gap_s)) return std::nullopt;
  const double u = (t - a.time_s) / (b.time_s - a.time_s);
  return Pose2{a.x_m + u * (b.x_m - a.x_m), a.y_m + u * (b.y_m - a.y_m),
               WrapAngle(a.heading_rad + u * AngleDiff(b.heading_rad, a.heading_rad))};
}

BeaconMap MrclamBeaconMap(const MrclamRecording& rec) {
  BeaconMap map;
  for (const MrclamLandmark& l : rec.landmarks) {
    Beacon b;
    b.id = l.subject;
    b.pose = {l.x_m, l.y_m, 0.0};
    b.covariance(0, 0) = l.x_sigma_m * l.x_sigma_m;
    b.covariance(1, 1) = l.y_sigma_m * l.y_sigma_m;
    map.beacons.push_back(b);
  }
  return map;  // landmarks are sorted by subject (reader)
}

PlanarRun BuildMrclamRun(const MrclamRecording& rec, const MrclamRunOptions& options,
                         MrclamRunStats* stats_out) {
  MrclamRunStats stats;
  PlanarRun run;
  run.odometry_kind = OdometryKind::kVelocity;
  run.sighting_kind = SightingKind::kRangeBearing;
  run.reference_rule = "Vicon pose interpolated at each step; steps in a Vicon gap longer than " +
                       Num(options.truth_max_gap_s) + " s or outside its span have no truth";
  const double delay = options.odometry_delay_s;
  const double t0 = rec.odometry.front().time_s + delay;
  std::vector<double> unix_time;  // of each step
  for (const MrclamOdometryRow& odometry_row : rec.odometry) {
    MrclamOdometryRow row = odometry_row;
    row.time_s += delay;
    if (!unix_time.empty() && row.time_s == unix_time.back()) {
      PlanarStep& s = run.steps.back();
      s.odom_v_mps = s.v_cmd_mps = row.v_mps;
      s.odom_w_radps = s.w_cmd_radps = row.w_radps;
      ++stats.odometry_rows_merged;
      continue;
    }
    PlanarStep s;
    s.time_s = row.time_s - t0;
    s.odom_v_mps = s.v_cmd_mps = row.v_mps;
    s.odom_w_radps = s.w_cmd_radps = row.w_radps;
    const auto truth = InterpolateTruth(rec.truth, row.time_s, options.truth_max_gap_s);
    s.reference_valid = truth.has_value();
    if (truth) s.reference = *truth;
    stats.steps_without_truth += truth ? 0 : 1;
    run.steps.push_back(s);
    unix_time.push_back(row.time_s);
  }
  // The first-order response to the commands (mrclam_run.h, odometry_time_constant_s).
  if (const double tau = options.odometry_time_constant_s; tau > 0.0 && !run.steps.empty()) {
    double v = run.steps.front().odom_v_mps, w = run.steps.front().odom_w_radps;
    for (std::size_t k = 0; k < run.steps.size(); ++k) {
      PlanarStep& s = run.steps[k];
      const double v_cmd = s.odom_v_mps, w_cmd = s.odom_w_radps;
      if (k + 1 == run.steps.size()) {
        s.odom_v_mps = s.v_cmd_mps = v;
        s.odom_w_radps = s.w_cmd_radps = w;
        break;
      }
      const double h = run.steps[k + 1].time_s - s.time_s, e = std::exp(-h / tau);
      const double mean = tau / h * (1.0 - e);  // of exp(-t / tau) over [0, h]
      s.odom_v_mps = s.v_cmd_mps = v_cmd + (v - v_cmd) * mean;
      s.odom_w_radps = s.w_cmd_radps = w_cmd + (w - w_cmd) * mean;
      v = v_cmd + (v - v_cmd) * e;
      w = w_cmd + (w - w_cmd) * e;
    }
  }
  // Dead reckoning from the first truth (or the origin without one) for pose consumers.
  for (std::size_t k = 0; k < run.steps.size(); ++k) {
    PlanarStep& s = run.steps[k];
    if (k == 0) {
      s.odom = s.reference_valid ? s.reference : Pose2{};
      continue;
    }
    const PlanarStep& p = run.steps[k - 1];
    const double dt = s.time_s - p.time_s, d = p.odom_v_mps * dt, turn = p.odom_w_radps * dt;
    s.odom = Compose(p.odom, {d * std::cos(0.5 * turn), d * std::sin(0.5 * turn), turn});
  }
  // Sightings, in step order (measurement times do not decrease).
  std::size_t step = 0;
  for (MrclamMeasurementRow m : rec.measurements) {
    m.time_s -= options.sighting_delay_s;
    if (m.time_s < unix_time.front()) {
      ++stats.measurements_before_start;
      continue;
    }
    while (step + 1 < unix_time.size() && unix_time[step + 1] <= m.time_s) ++step;
    // The nearer of the steps around the measurement.
    const std::size_t at = step + 1 < unix_time.size() &&
                                   unix_time[step + 1] - m.time_s < m.time_s - unix_time[step]
                               ? step + 1
                               : step;
    const auto it = rec.subject_of_barcode.find(m.barcode);
    if (it == rec.subject_of_barcode.end()) {
      ++stats.unknown_barcodes;
      continue;
    }
    const bool robot = it->second <= 5;
    if (robot && !options.keep_robot_sightings) {
      ++stats.robot_sightings_ignored;
      continue;
    }
    PlanarStep& s = run.steps[at];
    if (s.sighting_count == 0) s.first_sighting = static_cast<std::uint32_t>(run.sightings.size());
    run.sightings.push_back({it->second, m.range_m * std::cos(m.bearing_rad),
                             m.range_m * std::sin(m.bearing_rad), 0.0});
    ++s.sighting_count;
  }
  // Steps without sightings point at the end of the list (as the ENMT482 reader leaves them).
  std::uint32_t next = 0;
  for (PlanarStep& s : run.steps) {
    if (s.sighting_count == 0) s.first_sighting = next;
    else next = s.first_sighting + s.sighting_count;
  }
  if (stats_out != nullptr) *stats_out = stats;
  return run;
}

}  // namespace mcb
