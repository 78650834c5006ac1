// Planar trial runner: one loop for every planar estimator, and the per-step record (trial.h).
#include "mcb/robots/planar/planar_trial.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "mcb/core/angle.h"
#include "mcb/core/random.h"
#include "mcb/estimator/robot_lost_rule.h"
#include "mcb/robots/planar/beacon_sensor_model.h"
#include "mcb/robots/planar/laser_simulator.h"
#include "mcb/robots/planar/planar_ekf_estimator.h"
#include "mcb/robots/planar/planar_pf_estimator.h"

namespace mcb {

namespace {

// e' M^-1 e when M is positive definite, else NaN.
double Nees(const Eigen::Vector3d& e, const Eigen::Matrix3d& M) {
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(M);
  if (ldlt.info() == Eigen::Success && ldlt.isPositive() && (ldlt.vectorD().array() > 0.0).all())
    return e.dot(ldlt.solve(e));
  return std::numeric_limits<double>::quiet_NaN();
}

// Fills truth, estimate, sigma, errors and NEES of a record; with the reference's own
// covariance (recorded SLAM reference) also the NEES against P plus it.
void FillRecord(const PlanarStep& step, bool source_has_truth, const Pose2& est,
                const Eigen::Matrix3d& P, const PlanarRun& run, StepRecord* r) {
  r->time_s = step.time_s;
  r->estimate = {est.x_m, est.y_m, est.heading_rad};
  for (int i = 0; i < 3; ++i) r->sigma[static_cast<std::size_t>(i)] = std::sqrt(std::max(0.0, P(i, i)));
  r->has_truth = source_has_truth && step.reference_valid;
  if (!r->has_truth) return;
  const Pose2& t = step.reference;
  r->truth = {t.x_m, t.y_m, t.heading_rad};
  const Eigen::Vector3d e(est.x_m - t.x_m, est.y_m - t.y_m, AngleDiff(est.heading_rad, t.heading_rad));
  r->position_error_m = std::hypot(e[0], e[1]);
  r->heading_error_rad = e[2];
  if (const double nees = Nees(e, P); std::isfinite(nees)) {
    r->nees = nees;
    r->nees_dof = 3;
    if (run.reference_error_known) r->nees_reference = Nees(e, P + run.reference_covariance);
  }
}

// Empty when the belief is usable, else what is wrong with it.
std::string BeliefProblem(const Belief& b) {
  for (double m : b.mean)
    if (!std::isfinite(m)) return "the estimator returned a non-finite mean";
  if (!b.covariance.allFinite()) return "the estimator returned a non-finite covariance";
  const double scale = std::max(1.0, b.covariance.cwiseAbs().maxCoeff());
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      if (std::abs(b.covariance(i, j) - b.covariance(j, i)) > 1e-9 * scale)
        return "the estimator returned a covariance that is not symmetric";
  return {};
}

Pose2 FirstPose(const PlanarRun& run) {
  const PlanarStep& s = run.steps.front();
  return s.reference_valid ? s.reference : s.odom;
}

class PlanarTrialRunner final : public TrialRunner {
 public:
  PlanarTrialRunner(std::shared_ptr<const PlanarSource> source, PlanarEstimatorFactory factory,
                    std::uint64_t cost_per_step, bool laser_scans)
      : source_(std::move(source)),
        factory_(std::move(factory)),
        cost_per_step_(cost_per_step),
        free_space_(MakeFreeSpace(source_->grid(), source_->beacons(), InitParams{}.margin_m)),
        laser_(laser_scans ? source_->laser() : nullptr) {
    MCB_ASSERT(!laser_scans || laser_ != nullptr, "laser scans need a source with a laser");
  }

  TrialOutcome Run(const TrialContext& ctx, StepSink* trace) const override {
    const std::shared_ptr<const PlanarRun> run = source_->Generate(ctx.seed, ctx.trial);
    // Cannot happen for a validated source; reported, not asserted, so that a bad simulated
    // event shows up as a trial error.
    if (run == nullptr || run->steps.empty()) return ErrorOutcome("the planar run has no steps");
    Rng rng = MakeStream(ctx.seed, ctx.trial, Purpose::kFilter);
    Rng init_rng = MakeStream(ctx.seed, ctx.trial, Purpose::kInit);
    PlanarScenarioInfo info;
    info.beacons = &source_->beacons();
    info.camera_in_base = source_->camera_in_base();
    info.grid = source_->grid();
    info.free_space = &free_space_;
    info.init_pose = FirstPose(*run);
    info.odometry = run->odometry_kind;
    info.sightings = run->sighting_kind;
    info.fitted_noise = source_->fitted_noise();
    std::vector<double> ranges;
    if (laser_ != nullptr) {
      info.laser_angles_rad = laser_->beam_angles_rad();
      info.laser_max_range_m = laser_->params().max_range_m;
      info.laser_rate_hz = laser_->params().rate_hz;
      ranges.resize(info.laser_angles_rad.size());
    }
    double last_scan = -1.0;  // the scan index of the last scan given
    const bool range_bearing = run->sighting_kind == SightingKind::kRangeBearing;
    const bool velocity = run->odometry_kind == OdometryKind::kVelocity;
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    const EstimatorStreams streams{&rng, &init_rng, ctx.trial};
    MadeEstimator<PlanarEstimator> made = factory_(info, streams);
    if (made.estimator == nullptr)
      return ErrorOutcome(made.error.empty() ? "the estimator could not be made" : made.error);
    PlanarEstimator& estimator = *made.estimator;

    // The bound depends on the world only: computed once per trial, outside the estimator.
    const std::vector<StepBound> bound = source_->Bound(*run);
    TrialMetricsBuilder metrics(RobotLostRule(Robot::kPlanar));
    const bool truth = source_->has_truth();
    std::vector<PlanarSightingInput> sightings;
    for (std::size_t k = 0; k < run->steps.size(); ++k) {
      const PlanarStep& step = run->steps[k];
      const BeaconSighting* raw = run->sightings.data() + step.first_sighting;
      sightings.resize(step.sighting_count);
      for (std::uint32_t j = 0; j < step.sighting_count; ++j) {
        const BeaconSighting& z = raw[j];
        if (range_bearing) {
          sightings[j] = {z.id, SightingKind::kRangeBearing, kNaN, kNaN, kNaN, SightingRange(z),
                          std::atan2(z.y_m, z.x_m)};
        } else {
          sightings[j] = {z.id, SightingKind::kPose, z.x_m, z.y_m, z.heading_rad,
                          SightingRange(z), std::atan2(z.y_m, z.x_m)};
        }
      }
      PlanarStepInput in;
      in.index = k;
      in.time_s = step.time_s;
      in.dt_s = k == 0 ? 0.0 : step.time_s - run->steps[k - 1].time_s;
      in.v_cmd_mps = step.v_cmd_mps;
      in.w_cmd_radps = step.w_cmd_radps;
      in.odometry = run->odometry_kind;
      in.odom = step.odom;  // velocity odometry: the velocities integrated (a convenience)
      if (velocity) {
        in.odom_v_mps = step.odom_v_mps;
        in.odom_w_radps = step.odom_w_radps;
      }
      in.sightings = sightings.data();
      in.sighting_count = step.sighting_count;
      in.raw_step = &step;
      in.raw_sightings = raw;
      if (laser_ != nullptr) {
        const double scan = std::max(0.0, std::floor(step.time_s * laser_->params().rate_hz));
        if (k == 0 || scan != last_scan) {
          laser_->Scan(step.reference, ctx.seed, ctx.trial, static_cast<std::uint32_t>(scan), ranges);
          in.laser_ranges = ranges.data();
          last_scan = scan;
        }
      }
      Belief b;
      const StepStatus status = estimator.Step(in, &b);
      if (!status.ok) return ErrorOutcome("step " + std::to_string(k) + ": " + status.message);
      if (std::string problem = BeliefProblem(b); !problem.empty())
        return ErrorOutcome("step " + std::to_string(k) + ": " + problem);
      StepRecord r;
      r.step = k;
      FillRecord(step, truth, {b.mean[0], b.mean[1], b.mean[2]}, b.covariance, *run, &r);
      CopyDiagnostics(b, &r);
      if (k < bound.size()) {
        r.bound_position_sigma_m = bound[k].position_sigma_m;
        r.bound_heading_sigma_rad = bound[k].heading_sigma_rad;
      }
      r.odometry = {step.odom.x_m, step.odom.y_m, step.odom.heading_rad};
      metrics.Add(r);
      if (trace != nullptr) trace->OnStep(r);
    }
    return metrics.Finish();
  }
  bool has_truth() const override { return source_->has_truth(); }
  std::uint64_t CostPerTrial() const override {
    const auto run = source_->Generate(0, 0);  // every trial's run has the path's step count
    return run ? run->steps.size() * cost_per_step_ : 0;
  }

 private:
  std::shared_ptr<const PlanarSource> source_;
  PlanarEstimatorFactory factory_;
  std::uint64_t cost_per_step_;
  FreeSpace free_space_;
  const LaserSimulator* laser_;  // owned by source_; null: no scans
};

}  // namespace

std::shared_ptr<const TrialRunner> MakePlanarTrialRunner(std::shared_ptr<const PlanarSource> source,
                                                         PlanarEstimatorFactory factory,
                                                         std::uint64_t cost_per_step,
                                                         bool laser_scans) {
  return std::make_shared<PlanarTrialRunner>(std::move(source), std::move(factory), cost_per_step,
                                             laser_scans);
}

std::shared_ptr<const TrialRunner> MakePlanarParticleTrialRunner(
    std::shared_ptr<const PlanarSource> source, const ParticleFilterParams& params,
    std::shared_ptr<const LikelihoodField> laser_field) {
  const bool laser = params.sensors != PlanarSensors::kBeacons;
  MCB_ASSERT(!laser || laser_field != nullptr, "a laser particle filter needs its likelihood field");
  return MakePlanarTrialRunner(std::move(source), MakeParticleFilterFactory(params, std::move(laser_field)),
                               static_cast<std::uint64_t>(params.particles), laser);
}

std::shared_ptr<const TrialRunner> MakePlanarEkfTrialRunner(
    std::shared_ptr<const PlanarSource> source, const PlanarEkfParams& params) {
  return MakePlanarTrialRunner(std::move(source), MakePlanarEkfFactory(params), 1);
}

}  // namespace mcb
