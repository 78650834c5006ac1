#pragma once
// Scan matching against a SLAM particle's own map and the improved proposal built on it
// (Grisetti, Stachniss and Burgard, "Improved techniques for grid mapping with Rao-Blackwellized
// particle filters", IEEE T-RO 2007, section IV; as gmapping's ScanMatcher).
//
// Score: each used beam's end point (nav2's subsampling to match_beams, likelihood_field.h;
// max-range readings skipped) is compared with the surface of the particle's map: the sides
// between an occupied cell (log odds > 0) and a free one (< 0), which is where a beam of an
// occupancy-grid world ends (the laser simulator's beams stop where they enter the first
// occupied cell). d = the distance from the end point to the nearest such side of the occupied
// cells within kernel_cells of the cell holding it, exact and continuous below one cell (a
// cell's centre would pull every match half a cell into the walls, and the distance to
// gmapping's mean end point of a cell varies along a wall by up to half a cell, so a scan
// snaps to those points: measured on noise-free 90-beam scans from the true pose against a map
// of true poses, the hill climb's 90th-percentile error was 0.9-1.4 cm and 0.008 rad with the
// mean end point, 0.3-0.5 cm and 0.003 rad with the surface).
// Each beam adds -min(d, reach)^2 / (2 sigma_m^2), reach = min(kernel_cells cells,
// truncation_sigmas sigma_m): a truncated quadratic (a robust M-estimator), continuous in the
// pose because every point within kernel_cells cells lies in the window; so a beam that meets
// nothing of the map yet (new ground, a spurious reading) counts as one at `reach`, and moving
// the scan to bring such beams onto mapped walls gains nothing (a constant miss penalty above
// the kernel's values made every match pull new beams onto old walls). The scan's
// log-likelihood is the sum divided by likelihood_gain (gmapping's ogain: the beams are not
// independent, and an untempered product makes the weights degenerate). Matched beams: those
// with some of the map's surface in their window.
//
// HillClimb: gmapping's optimiser: from a start pose, try the six moves +-linear_step in x and
// y and +-angular_step in heading (map frame) and take the best one that raises the objective;
// when none does, halve the steps; stop after `refinements` halvings (at most 200 evaluations).
// The objective is the scan's log-likelihood plus the motion prior's log density: the mode of
// Grisetti's target p(z | m, x) p(x | x_{t-1}, u), where gmapping climbs the scan score alone
// (which lets a match wander along a wall or a corridor however well the odometry knows it).
//
// Proposal (Grisetti 2007, eqs. 9-12): around the match x*, the K = 27 points x* + (i 0.01 m,
// j 0.01 m, k 0.005 rad), i, j, k in {-1, 0, 1} (gmapping's llsamplerange/lasamplerange), each
// weighed by p(z | m, x_j) p(x_j | x_{t-1}, u); their weighted mean and covariance are the
// Gaussian the new pose is drawn from, and eta = sum of the weights is the particle's weight
// factor. Units m, rad; frame: map.
#include <Eigen/Core>
#include <limits>
#include <span>
#include <vector>

#include "mcb/core/random.h"
#include "mcb/robots/planar/planar_types.h"
#include "mcb/robots/planar/tiled_log_odds_map.h"

namespace mcb {

// Defaults: gmapping's (sigma 0.05, kernelSize 1, lstep 0.05, astep 0.05, iterations 5, ogain 3)
// and nav2's 60 beams for the matcher's beam count.
struct ScanMatchParams {
  double sigma_m = 0.05;
  int kernel_cells = 1;
  double linear_step_m = 0.05;
  double angular_step_rad = 0.05;
  int refinements = 5;
  double likelihood_gain = 3.0;
  int match_beams = 60;
  double min_matched_fraction = 0.0;  // below: the match is not trusted (gmapping's minimumScore)
  double truncation_sigmas = 2.0;     // a beam's distance counts up to this many sigma_m
};

struct ScanScore {
  double log_likelihood = 0.0;  // tempered by likelihood_gain
  int matched = 0;              // beams with some of the map's surface in their window
  int used = 0;                 // beams with a reading below max range
};

// The Gaussian proposal around a match and its weight factor.
struct ScanProposal {
  Pose2 mean;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // (x, y, heading)
  double log_eta = 0.0;
};

class ScanMatcher {
 public:
  // beam_angles_rad: all beams of the laser, base frame; max_range_m > 0.
  ScanMatcher(const ScanMatchParams& params, std::span<const double> beam_angles_rad, double max_range_m);

  const ScanMatchParams& params() const { return params_; }
  // ranges: one per beam of the laser (all of them, not only the used ones).
  ScanScore Score(const TiledLogOddsMap& map, const Pose2& pose, std::span<const double> ranges) const;
  // Maximises Score(x).log_likelihood + prior(x) (prior(x) = log p(x | x_{t-1}, u), or 0 for a
  // pure scan match); *best: the scan's score at the result.
  template <class LogPrior>
  Pose2 HillClimb(const TiledLogOddsMap& map, const Pose2& start, std::span<const double> ranges,
                  LogPrior&& log_prior, ScanScore* best) const;
  // motion_log_density(pose) = log p(pose | x_{t-1}, u).
  template <class MotionLogDensity>
  ScanProposal Propose(const TiledLogOddsMap& map, const Pose2& match, std::span<const double> ranges,
                       MotionLogDensity&& motion_log_density) const;

  // One draw from the proposal's Gaussian.
  static Pose2 Sample(const ScanProposal& proposal, Rng& rng);

 private:
  ScanProposal FromSamples(const Pose2& match, const double* log_q, const Pose2* points) const;

  ScanMatchParams params_;
  double max_range_m_;
  std::vector<int> beams_;                 // the used beams
  std::vector<double> cos_a_, sin_a_;      // of their angles
};

template <class LogPrior>
Pose2 ScanMatcher::HillClimb(const TiledLogOddsMap& map, const Pose2& start, std::span<const double> ranges,
                             LogPrior&& log_prior, ScanScore* best_out) const {
  constexpr int kMaxEvaluations = 200;
  Pose2 current = start;
  ScanScore current_score = Score(map, current, ranges);
  double current_value = current_score.log_likelihood + log_prior(current);
  double ls = params_.linear_step_m, as = params_.angular_step_rad;
  int refinement = 0, evaluations = 1;
  double best = -std::numeric_limits<double>::infinity();
  while (evaluations + 6 <= kMaxEvaluations) {
    if (!(current_value > best)) {  // no move helped: refine
      if (++refinement > params_.refinements) break;
      ls *= 0.5;
      as *= 0.5;
    }
    best = current_value;
    const Pose2 centre = current;
    const Pose2 moves[6] = {{ls, 0, 0}, {-ls, 0, 0}, {0, ls, 0}, {0, -ls, 0}, {0, 0, as}, {0, 0, -as}};
    for (const Pose2& m : moves) {
      const Pose2 q{centre.x_m + m.x_m, centre.y_m + m.y_m, WrapAngle(centre.heading_rad + m.heading_rad)};
      const ScanScore sc = Score(map, q, ranges);
      const double v = sc.log_likelihood + log_prior(q);
      ++evaluations;
      if (v > current_value) {
        current_value = v;
        current_score = sc;
        current = q;
      }
    }
  }
  if (best_out != nullptr) *best_out = current_score;
  return current;
}

template <class MotionLogDensity>
ScanProposal ScanMatcher::Propose(const TiledLogOddsMap& map, const Pose2& match,
                                  std::span<const double> ranges,
                                  MotionLogDensity&& motion_log_density) const {
  constexpr double kLinear_m = 0.01, kAngular_rad = 0.005;
  Pose2 points[27];
  double log_q[27];
  int j = 0;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dh = -1; dh <= 1; ++dh, ++j) {
        points[j] = {match.x_m + dx * kLinear_m, match.y_m + dy * kLinear_m, match.heading_rad + dh * kAngular_rad};
        log_q[j] = Score(map, points[j], ranges).log_likelihood + motion_log_density(points[j]);
      }
  return FromSamples(match, log_q, points);
}

}  // namespace mcb
