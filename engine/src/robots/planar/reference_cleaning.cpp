// Reference cleaning for the recorded planar run; the rules are documented in the header.
// Rule 1 is the ENMT482 course convention (DESIGN.md); rule 2 is an odometry-predicted
// consistency gate, the "odometry as a short-term reference" idea of Thrun, Burgard and Fox,
// Probabilistic Robotics (2005), 5.4 (odometry is accurate over short distances).
#include "mcb/robots/planar/reference_cleaning.h"

#include <cmath>
#include <string>

#include "mcb/core/angle.h"
#include "mcb/core/input_error.h"

namespace mcb {
namespace {

struct Anchor {
  std::size_t step = 0;
  double path_m = 0.0;   // cumulative odometry path length at the anchor
  double turn_rad = 0.0; // cumulative odometry absolute turning at the anchor
};

bool Consistent(const PlanarRun& run, const std::vector<double>& path_m,
                const std::vector<double>& turn_rad, const Anchor& g, std::size_t k,
                const ReferenceCleaningOptions& o) {
  const PlanarStep& a = run.steps[g.step];
  const PlanarStep& b = run.steps[k];
  const Pose2 pred = Compose(a.reference, Between(a.odom, b.odom));
  const double s = std::abs(path_m[k] - g.path_m);
  const double t = std::abs(turn_rad[k] - g.turn_rad);
  const double dp = std::hypot(pred.x_m - b.reference.x_m, pred.y_m - b.reference.y_m);
  const double dh = std::abs(AngleDiff(pred.heading_rad, b.reference.heading_rad));
  return dp <= o.glitch_position_m + o.drift_position_per_m * s &&
         dh <= o.glitch_heading_rad + o.drift_heading_per_m * s + o.drift_heading_per_rad * t;
}

}  // namespace

void OdometryToMapFrame(PlanarRun* run) {
  if (run->steps.empty()) return;
  const Pose2 map_T_odom = Compose(run->steps[0].reference, Inverse(run->steps[0].odom));
  for (auto& s : run->steps) s.odom = Compose(map_T_odom, s.odom);
}

std::vector<ReferenceFlag> ClassifyReference(const PlanarRun& run,
                                             const ReferenceCleaningOptions& o) {
  const std::size_t n = run.steps.size();
  std::vector<ReferenceFlag> flag(n, ReferenceFlag::kGood);
  if (n == 0) return flag;
  // Rule 1.
  if (o.jump_m > 0.0) {
    Pose2 last = run.steps[0].reference;
    for (std::size_t k = 1; k < n; ++k) {
      const Pose2& p = run.steps[k].reference;
      if (std::hypot(p.x_m - last.x_m, p.y_m - last.y_m) > o.jump_m) {
        flag[k] = ReferenceFlag::kJump;
      } else {
        last = p;
      }
    }
  }
  if (!o.detect_glitches) return flag;
  // Cumulative odometry path length and turning, for the drift allowance.
  std::vector<double> path_m(n, 0.0), turn_rad(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) {
    const Pose2 d = Between(run.steps[k - 1].odom, run.steps[k].odom);
    path_m[k] = path_m[k - 1] + std::hypot(d.x_m, d.y_m);
    turn_rad[k] = turn_rad[k - 1] + std::abs(d.heading_rad);
  }
  // Rule 2.
  Anchor g;
  std::size_t excursion_start = 0;  // first step of the current excursion; 0 when none
  std::size_t excursion_len = 0;
  for (std::size_t k = 1; k < n; ++k) {
    if (flag[k] == ReferenceFlag::kJump) continue;
    if (Consistent(run, path_m, turn_rad, g, k, o)) {
      flag[k] = ReferenceFlag::kGood;
      g = {k, path_m[k], turn_rad[k]};
      excursion_start = 0;
      excursion_len = 0;
      continue;
    }
    flag[k] = ReferenceFlag::kGlitch;
    if (excursion_len == 0) excursion_start = k;
    ++excursion_len;
    if (static_cast<int>(excursion_len) > o.max_excursion_steps) {
      // A lasting correction: re-anchor on the excursion's first step and judge it again.
      g = {excursion_start, path_m[excursion_start], turn_rad[excursion_start]};
      flag[excursion_start] = ReferenceFlag::kGood;
      k = excursion_start;
      excursion_start = 0;
      excursion_len = 0;
    }
  }
  return flag;
}

PlanarRun PreparePlanarRun(PlanarRun run, const ReferenceCleaningOptions& o) {
  OdometryToMapFrame(&run);
  const std::vector<ReferenceFlag> flag = ClassifyReference(run, o);
  const std::size_t n = run.steps.size();
  run.reference_jumps_excluded = 0;
  run.reference_glitches_excluded = 0;
  for (std::size_t k = 0; k < n; ++k) {
    run.steps[k].reference_valid = flag[k] == ReferenceFlag::kGood;
    run.reference_jumps_excluded += flag[k] == ReferenceFlag::kJump;
    run.reference_glitches_excluded += flag[k] == ReferenceFlag::kGlitch;
  }
  // Fill excluded stretches [a, b) between good steps a-1 and b (b == n: no closure).
  std::size_t k = 1;
  while (k < n) {
    if (run.steps[k].reference_valid) {
      ++k;
      continue;
    }
    const std::size_t a = k;
    while (k < n && !run.steps[k].reference_valid) ++k;
    const std::size_t b = k;
    const PlanarStep& start = run.steps[a - 1];
    Pose2 closure{};  // correction at b: Between(dead-reckoned pose at b, reference at b)
    if (b < n) {
      const Pose2 dr = Compose(start.reference, Between(start.odom, run.steps[b].odom));
      closure = {run.steps[b].reference.x_m - dr.x_m, run.steps[b].reference.y_m - dr.y_m,
                 AngleDiff(run.steps[b].reference.heading_rad, dr.heading_rad)};
    }
    for (std::size_t j = a; j < b; ++j) {
      const double f = static_cast<double>(j - a + 1) / static_cast<double>(b - a + 1);
      Pose2 p = Compose(start.reference, Between(start.odom, run.steps[j].odom));
      p.x_m += f * closure.x_m;
      p.y_m += f * closure.y_m;
      p.heading_rad = WrapAngle(p.heading_rad + f * closure.heading_rad);
      run.steps[j].reference = p;
    }
  }
  run.reference_rule =
      "jump: SLAM position > " + Num(o.jump_m) + " m from the last good one; glitch: SLAM pose " +
      "vs odometry-predicted from the last good step, tolerance " + Num(o.glitch_position_m) +
      " m + " + Num(o.drift_position_per_m) + " m/m, " + Num(o.glitch_heading_rad) + " rad + " +
      Num(o.drift_heading_per_m) + " rad/m + " + Num(o.drift_heading_per_rad) +
      " rad/rad; excursions > " + std::to_string(o.max_excursion_steps) + " steps re-anchor";
  return run;
}

}  // namespace mcb
