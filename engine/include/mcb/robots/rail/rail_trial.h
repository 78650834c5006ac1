#pragma once
// One rail sweep point as a TrialRunner: a source (a recorded run, or a simulated world that
// replays a recorded command profile) and any RailEstimator (the built-in EKF,
// robots/rail/rail_ekf_estimator.h, or a plugin), made per trial by a RailEstimatorFactory and run
// by one loop. Everything that does not depend on the trial (modelled speeds, truth velocity)
// is computed once in the constructor; Run() allocates only the per-trial truth of a simulated
// world and the readings of the sensors the estimator reads (synthesised before the steps, in
// blocks: the draws, then h and sigma as vectorised columns).
//
// Per step k the estimator gets t_k, dt (0 at step 0), the command, the fitted motion model's
// speed s_k and all six raw readings (the recorded ones, NaN where absent, or the simulated
// ones). Initial belief (RailScenarioInfo::init_x_m, init_sigma_m): with init kTruth and truth,
// the first true position plus N(0, init_sigma_m^2) drawn from MakeStream(seed, trial, kInit),
// the way a tracking benchmark hands the filter its start; else init_x_m with prior_sigma_m.
// A step fails the trial (an error outcome with the message) when the estimator returns an
// error, or a non-finite position or Var[x] (or a negative Var[x]).
// Record: estimate [x, v, NaN], sigma [sqrt(P00), sqrt(P11), NaN], NEES on position (dof 1);
// lost rule RobotLostRule(kRail) (estimator/robot_lost_rule.h).
//
// Simulated world (trial k, MakeStream(seed, k, kWorld, substream)): substream 0 drives the
// truth x_{j+1} = x_j + dt (s_j + e_j) + w_j, s from the fitted motion model, e a Gauss-Markov
// speed error (tau, sigma) and w white (q_white), x clamped to the span of the profile's
// recorded truth (the rail's ends; [0.1, 3.3] m without truth); substream 1 + i
// drives sensor i: z = h(x(t - delay)) + sigma(x) n, replaced with probability outlier_rate by a
// draw from the distribution of outlier readings seen in calibration (its 5% quantiles). Each
// sensor has its own stream, so trial k sees the same world whatever sensors the estimator uses
// (common random numbers). The world's normals are the ziggurat's (mcb/core/ziggurat.h), drawn
// 256 at a time from the stream: substream 0 gives e_0, then w_j and e's innovation per step in
// turn; a sensor's stream gives per block of 256 steps the block's n, then one word per step
// whose low and high 32-bit halves are the outlier test's uniform and the outlier's quantile.
// With correlated_errors each sensor with a fitted correlation (corr_fraction c > 0,
// corr_length_m L) reads z = h + sigma (b_k + sqrt(1 - c) n_k), b a Gauss-Markov process in the
// sensor's travelled distance (rail_error_states.h): b_0 = sqrt(c) m_0, b_k = r b_{k-1} +
// sqrt(c (1 - r^2)) m_k, r = exp(-|x_d,k - x_d,k-1| / L), x_d its delayed true position, m the
// ziggurat's normals of the sensor's own stream MakeStream(seed, k, kWorld, 1 + 6 + i) (so the
// n draws and every other number are those of the world without it); at rest b is held.
// The world's posterior Cramer-Rao bound (rail_crlb.h) is computed once
// per simulated trial from its truth and the prior, and goes into every step record.
#include <memory>
#include <vector>

#include "mcb/robots/rail/rail_estimator.h"
#include "mcb/estimator/robot_lost_rule.h"
#include "mcb/robots/rail/rail_log.h"
#include "mcb/robots/rail/rail_models.h"
#include "mcb/runner/trial.h"

namespace mcb {

enum class RailFusion { kSequential, kBlue };

struct RailFilterConfig {
  std::vector<RailSensor> sensors = {RailSensor::kSonar1, RailSensor::kIr3, RailSensor::kIr4};
  RailFusion fusion = RailFusion::kSequential;
  RailMotionModel motion;          // the filter's motion model and its q
  bool velocity_state = true;      // [x, e] (speed error as Gauss-Markov) or x only
  double gate_chi2 = 6.6349;       // chi-square(1) 99% quantile
  bool compensate_delay = true;
  int lockout_steps = 5;           // steps with every in-range reading gated out before...
  double lockout_inflation = 2.0;  // ...P is multiplied by this each further step
  // A standstill (the motion model's speed 0 over the last interval) holds the belief: the robot
  // does not move (no drift, no process noise), and each reading of the unchanged position
  // repeats the error of the one taken on arrival (the sensors' error is correlated over
  // position, not time), so it is no new information and is left out. The rail simulator draws
  // its world the same way (rail_trial.cpp).
  bool hold_at_rest = true;
  // Moving, the same correlation over position, partly: a sequential update scales a reading's
  // variance by CorrelatedReadingVarianceScale (robots/rail/calib/error_correlation.h) of the
  // sensor's fitted correlation and the distance from its last used reading. Off by default:
  // the rail simulator does not draw correlated errors yet.
  bool sensor_correlation = false;
  // The same correlation as a state per sensor that shows it (fitted c > 0): the EKF estimates
  // the shared error and subtracts it (robots/rail/rail_error_states.h). Sequential fusion.
  bool sensor_error_state = true;
  // Initial belief: kTruth starts at the first true position plus init_sigma_m noise (drawn from
  // MakeStream(seed, trial, kInit)), the way a tracking benchmark hands the filter its start;
  // kPrior (and runs without truth) at init_x_m with init_sigma_m.
  enum class Init { kTruth, kPrior } init = Init::kTruth;
  double init_x_m = 1.5, init_sigma_m = 0.01;
  double prior_sigma_m = 2.0;      // init_sigma_m for kPrior / no truth
};

struct RailTrialSetup {
  std::shared_ptr<const RailLog> run;       // recorded run, or the simulated run's profile
  std::shared_ptr<const RailModels> models;  // sensor models (+ the world's motion model)
  bool simulated = false;
  bool correlated_errors = true;  // simulated: sensors' errors correlated over position (above)
  // The EKF's configuration, and the initial belief's (init, init_x_m, init_sigma_m,
  // prior_sigma_m) for every estimator.
  RailFilterConfig filter;
  // The estimator; empty: the built-in EKF configured by `filter`.
  RailEstimatorFactory estimator;
  // Bit s (RailSensor order): the estimator reads sensor s. The others are given as NaN and a
  // simulated world does not synthesise them (each sensor has its own stream, so this changes
  // no other number). The built-in EKF reads its `sensors`; a plugin all six.
  unsigned readings_used = (1u << kRailSensorCount) - 1;
  LostRule lost_rule = RobotLostRule(Robot::kRail);
};

class RailTrialRunner final : public TrialRunner {
 public:
  explicit RailTrialRunner(RailTrialSetup setup);
  TrialOutcome Run(const TrialContext& context, StepSink* trace) const override;
  bool has_truth() const override { return setup_.simulated || setup_.run->has_truth(); }
  std::uint64_t CostPerTrial() const override { return model_speed_.size(); }  // one step each

 private:
  // Fills truth (size n) of a simulated world for trial `context`.
  void SimulateTruth(const TrialContext& context, std::vector<double>* truth,
                     std::vector<double>* velocity) const;
  // Fills z (size of truth) with simulated sensor `sensor`'s readings of that truth: a block of
  // draws from its stream, then the delayed truth, h, sigma and the outliers as columns.
  // `delayed`: the truth at the sensor's reading times t_k - delay (DelayedTruth).
  void SimulateReadings(const TrialContext& context, int sensor, const double* delayed,
                        std::vector<double>* z) const;
  // out[k] = truth at t_k - delay of `sensor` (InterpolateAt, calib/delay.h), from delayed_.
  void DelayedTruth(int sensor, const std::vector<double>& truth, std::vector<double>* out) const;

  RailTrialSetup setup_;
  std::vector<double> model_speed_;               // s_k of the fitted model (world, input)
  std::vector<double> truth_velocity_;            // recorded: central differences of range
  // Simulated: per interval [t_k, t_k+1] the world's factors, the same for every trial: the
  // drift's decay a = exp(-dt / tau), the white position noise's sigma and the drift noise's
  // sigma (rail_trial.cpp, SimulateTruth; the bound reads the decay too).
  std::vector<double> world_decay_, world_w_sigma_, world_e_sigma_;
  // Simulated, per sensor with a delay: where x(t_k - delay) lies in the truth, the same for
  // every trial: between truth[lo_k] and truth[lo_k + 1] at fraction u_k, or truth[lo_k] itself
  // where u_k < 0 (a time before the first step or after the last).
  struct DelayedIndex {
    std::vector<std::size_t> lo;
    std::vector<double> u;
  };
  std::array<DelayedIndex, kRailSensorCount> delayed_;
  double rail_lo_m_ = 0.1, rail_hi_m_ = 3.3;       // the recorded truth's span (the rail's ends)
};

}  // namespace mcb
