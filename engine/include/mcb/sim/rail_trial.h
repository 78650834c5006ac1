#pragma once
// One rail sweep point as a TrialRunner: a source (a recorded run, or a simulated world that
// replays a recorded command profile) and the rail EKF (filters/rail_ekf.h). Everything that
// does not depend on the trial (modelled speeds, delay offsets, truth velocity) is computed once
// in the constructor; Run() allocates only the per-trial truth of a simulated world.
//
// Simulated world (trial k, MakeStream(seed, k, kWorld, substream)): substream 0 drives the
// truth x_{j+1} = x_j + dt (s_j + e_j) + w_j, s from the fitted motion model, e a Gauss-Markov
// speed error (tau, sigma) and w white (q_white), x clamped to the span of the profile's
// recorded truth (the rail's ends; [0.1, 3.3] m without truth); substream 1 + i
// drives sensor i: z = h(x(t - delay)) + sigma(x) n, replaced with probability outlier_rate by a
// draw from the distribution of outlier readings seen in calibration (its 5% quantiles). Each sensor has its own stream, so
// trial k sees the same world whatever sensors the filter uses (common random numbers).
#include <memory>
#include <vector>

#include "mcb/io/rail_log.h"
#include "mcb/models/rail_models.h"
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
  RailFilterConfig filter;
  LostRule lost_rule{0.1, 20, 0.05};
};

class RailTrialRunner final : public TrialRunner {
 public:
  explicit RailTrialRunner(RailTrialSetup setup);
  TrialOutcome Run(const TrialContext& context, StepSink* trace) const override;
  bool has_truth() const override { return setup_.simulated || setup_.run->has_truth(); }
  std::uint64_t CostPerTrial() const override { return filter_speed_.size(); }  // one EKF step each

 private:
  // Fills truth (size n) of a simulated world for trial `context`.
  void SimulateTruth(const TrialContext& context, std::vector<double>* truth,
                     std::vector<double>* velocity) const;

  RailTrialSetup setup_;
  std::vector<double> filter_speed_;              // s_k of the filter's motion model
  std::vector<double> filter_disp_;               // cumulative displacement D_k (filter model)
  std::vector<std::vector<double>> offset_;       // per selected sensor: D_k - D(t_k - delay)
  std::vector<double> world_speed_;               // s_k of the fitted model (simulation)
  std::vector<double> truth_velocity_;            // recorded: central differences of range
  double rail_lo_m_ = 0.1, rail_hi_m_ = 3.3;       // simulated truth stays in the profile's span
};

}  // namespace mcb
