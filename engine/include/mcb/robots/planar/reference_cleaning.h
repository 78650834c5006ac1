#pragma once
// Preparing a recorded planar run: odometry into the map frame, and cleaning of the SLAM
// reference ("truth") so that its jumps and glitches are left out of the error metrics.
//
// Odometry: the rigid transform T = slam_0 (+) inverse(odom_0) takes odom pose 0 onto SLAM pose 0;
// every odometry pose becomes T (+) odom_k (DESIGN.md).
//
// Rules, applied in this order (a step is excluded by the first rule that fires):
//  1. Jump rule (DESIGN.md, the course convention): a SLAM position more than `jump_m` (2 m)
//     from the last good SLAM position is missing; the last good one is kept as the anchor.
//  2. Glitch rule (catches what rule 1 misses: short excursions of 0.1-1 m and heading flips that
//     come back): the SLAM pose of step k is compared with the pose odometry predicts from the
//     last good step g, pred_k = slam_g (+) Between(odom_g, odom_k). The step is good when
//       |pred_k - slam_k| <= glitch_position_m + drift_position_per_m * s_gk   and
//       |heading(pred_k) - heading(slam_k)| <= glitch_heading_rad + drift_heading_per_m * s_gk
//                                               + drift_heading_per_rad * a_gk,
//     where s_gk and a_gk are the odometry path length (m) and absolute turning (rad) from g to
//     k (the tolerance grows with the odometry's own drift). A good step becomes the new anchor.
//     An excursion that lasts longer than `max_excursion_steps` is taken as a lasting SLAM
//     correction (e.g. a loop closure), not a glitch: the anchor moves to its first step and the
//     steps of the excursion are judged again against the new anchor.
// Excluded steps keep reference_valid = false and their reference pose is filled in for
// continuity (odometry dead-reckoned from the last good step, with the closure error to the next
// good step spread linearly): good enough as a simulator's truth path, never scored.
#include <vector>

#include "mcb/robots/planar/planar_types.h"

namespace mcb {

struct ReferenceCleaningOptions {
  double jump_m = 2.0;                 // rule 1; <= 0 disables it
  bool detect_glitches = true;         // rule 2
  double glitch_position_m = 0.2;      // base tolerances of rule 2
  double glitch_heading_rad = 0.15;
  double drift_position_per_m = 0.05;  // odometry drift allowance, per m travelled
  double drift_heading_per_m = 0.05;   // rad per m travelled
  double drift_heading_per_rad = 0.05; // rad per rad turned
  int max_excursion_steps = 100;       // longer excursions re-anchor (see above)
};

enum class ReferenceFlag : unsigned char { kGood, kJump, kGlitch };

// T = slam_0 (+) inverse(odom_0) applied to every step (raw run -> odometry in the map frame).
void OdometryToMapFrame(PlanarRun* run);

// Per-step classification of a run whose odometry is already in the map frame (any frame
// rigidly attached to it works: rule 2 uses only odometry increments). Step 0 is always good.
std::vector<ReferenceFlag> ClassifyReference(const PlanarRun& run,
                                             const ReferenceCleaningOptions& options);

// Raw run (as ParsePlanarLog gives it) -> prepared run: odometry in the map frame, reference
// classified, excluded steps filled in, counts and the rule text set.
PlanarRun PreparePlanarRun(PlanarRun raw, const ReferenceCleaningOptions& options);

}  // namespace mcb
