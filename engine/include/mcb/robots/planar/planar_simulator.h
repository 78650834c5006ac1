#pragma once
// Simulated planar runs (DESIGN.md "A simulated planar run"): the truth is a recorded path (the
// cleaned SLAM reference), odometry increments are drawn from the truth's increments through the
// fitted odometry model (bias and rot1-trans-rot2 noise, Thrun et al., Probabilistic Robotics,
// Table 5.6; the truth's step decomposed as the filters decompose a reading, DecomposeOdometry,
// and the noise evaluated at the reported increment), and beacon sightings are drawn from the fitted sensor model (field of view, range
// limits, detection rate vs range, range/bearing/orientation noise growing with range,
// outliers). Everything random comes from the Rng passed in: MakeStream(seed, trial,
// Purpose::kWorld) gives trial k the same world at every sweep point.
//
// Events: a kidnap moves the truth at step K by (dx, dy, dheading) (the robot keeps driving the
// recorded path shape from there, in its body frame) or onto recorded step `to_step`; odometry
// does not see it. An odometry jump adds a false (dx, dy, dheading) to the odometry from step K
// on (applied the same way to the odometry path). Frames: map; units m, rad.
#include <cstdint>
#include <vector>

#include "mcb/core/random.h"
#include "mcb/robots/planar/planar_noise_fit.h"
#include "mcb/robots/planar/planar_types.h"

namespace mcb {

struct PlanarEvent {
  enum class Type { kKidnap, kOdometryJump };
  Type type = Type::kKidnap;
  std::uint64_t step = 0;
  double dx_m = 0.0, dy_m = 0.0, dheading_rad = 0.0;
  std::int64_t to_step = -1;  // kidnap only: >= 0 teleports onto that recorded step instead
};

// Moves `path` (poses indexed by step) from event.step on: p_k' = P' (+) Between(p_K, p_k) with
// P' = p_K + (dx, dy, dheading), or the recorded poses from `to_step` on (clamped at the end).
void ApplyPathJump(const PlanarEvent& event, std::vector<Pose2>* path);

// Adds an odometry jump to a run's odometry (steps before event.step are unchanged).
void ApplyOdometryJump(const PlanarEvent& event, PlanarRun* run);

// The truth path of a simulation, from a prepared recorded run: the SLAM reference is jittery
// (about 2 cm and 0.01 rad per step) and corrects itself in jumps of 1-3 cm, even at rest, which
// would make the odometry model's rot1 meaningless at small steps. The truth is therefore the
// recorded odometry laid onto the reference by a smoothed map-frame correction (the map -> odom
// transform a SLAM system publishes): truth_k = C_k (+) q_k, where q is the recorded odometry
// path (each step with its direction, short ones too, as the filters decompose a reading:
// odometry_increment.h) and C_k the mean of c_j = ref_j (+) inverse(q_j) (positions averaged,
// headings by circular mean) over the steps j within h driving steps of k (steps of
// kDrivingStepM or more). So the truth obeys the odometry model's physics: where the recorded
// odometry stands still (or makes a short step, such as a turn's sideways swing of the base
// frame) the correction is held and the truth moves exactly as the odometry does (at rest it does
// not move; the recorded run's SLAM pose does not creep there either, it only jumps); the
// correction changes only while the robot drives, in the map frame, so a turn does not swing the
// truth about the odometry's position. It follows the reference to within the reference's
// jitter. h = 0 returns the reference itself.
//
// kDrivingStepM is the smoothing window's clock, not a decomposition: a step of 5 mm or more
// (about a sixth of the lab run's median step, 2.8 cm) drives and advances the clock; shorter
// steps (standstill and turns in place: 120 of the run's 3510 steps, 56 of them at rest) do not.
inline constexpr double kDrivingStepM = 5e-3;
std::vector<Pose2> SmoothTruthPath(const PlanarRun& run, int half_window_steps);

class PlanarSimulator {
 public:
  // `path`: a prepared recorded run; the truth is SmoothTruthPath(path, smooth_steps) (every step
  // is used; the cleaning's fill-in gives excluded steps a continuous pose). Its commands and
  // times are kept.
  PlanarSimulator(const PlanarRun& path, BeaconMap beacons, PlanarNoiseModel model,
                  Pose2 camera_in_base, std::vector<PlanarEvent> events, int smooth_steps = 10);

  // One simulated run; every step has reference_valid = true (the truth is known).
  PlanarRun Generate(Rng& world) const;

  const PlanarNoiseModel& model() const { return model_; }
  const BeaconMap& beacons() const { return beacons_; }
  Pose2 camera_in_base() const { return camera_in_base_; }
  std::size_t steps() const { return truth_.size(); }
  // The step of the first kidnap (steps() when there is none).
  std::uint64_t FirstKidnapStep() const;

 private:
  std::vector<Pose2> truth_;       // after kidnaps
  std::vector<Pose2> increments_;  // what odometry sees at step k (from k-1); [0] unused
  std::vector<double> time_s_, v_cmd_mps_, w_cmd_radps_;
  BeaconMap beacons_;
  PlanarNoiseModel model_;
  Pose2 camera_in_base_;
  std::vector<PlanarEvent> events_;
};

}  // namespace mcb
