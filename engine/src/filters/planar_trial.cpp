// Planar trial runners: the filter loop of one trial and the per-step record (trial.h).
#include "mcb/filters/planar_trial.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "mcb/core/angle.h"
#include "mcb/core/random.h"

namespace mcb {

namespace {

// Fills truth, estimate, sigma, errors and NEES of a record.
void FillRecord(const PlanarStep& step, bool source_has_truth, const Pose2& est,
                const Eigen::Matrix3d& P, StepRecord* r) {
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
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(P);
  if (ldlt.info() == Eigen::Success && ldlt.isPositive() && (ldlt.vectorD().array() > 0.0).all()) {
    r->nees = e.dot(ldlt.solve(e));
    r->nees_dof = 3;
  }
}

Pose2 FirstPose(const PlanarRun& run) {
  const PlanarStep& s = run.steps.front();
  return s.reference_valid ? s.reference : s.odom;
}

// A trial whose source produced no steps (cannot happen for a validated source; reported, not
// asserted, so that a bad simulated event shows up as a trial error).
TrialOutcome EmptyRunOutcome() {
  TrialOutcome out;
  out.error = true;
  out.error_message = "the planar run has no steps";
  return out;
}

class ParticleTrialRunner final : public TrialRunner {
 public:
  ParticleTrialRunner(std::shared_ptr<const PlanarSource> source, const ParticleFilterParams& p)
      : source_(std::move(source)),
        params_(p),
        free_space_(MakeFreeSpace(source_->grid(), source_->beacons(), p.init.margin_m)) {}

  TrialOutcome Run(const TrialContext& ctx, StepSink* trace) const override {
    const std::shared_ptr<const PlanarRun> run = source_->Generate(ctx.seed, ctx.trial);
    if (run == nullptr || run->steps.empty()) return EmptyRunOutcome();
    Rng rng = MakeStream(ctx.seed, ctx.trial, Purpose::kFilter);
    Rng init_rng = MakeStream(ctx.seed, ctx.trial, Purpose::kInit);
    PlanarParticleFilter pf(params_, source_->beacons(), source_->camera_in_base(), free_space_);
    if (params_.init.type == InitType::kGlobal) {
      pf.InitGlobal(init_rng);
    } else {
      pf.InitAroundPose(FirstPose(*run), init_rng);
    }
    TrialMetricsBuilder metrics(PlanarLostRule());
    const bool truth = source_->has_truth();
    for (std::size_t k = 0; k < run->steps.size(); ++k) {
      const PlanarStep& step = run->steps[k];
      if (k > 0) pf.Predict(run->steps[k - 1], step, rng);
      const UpdateReport u = pf.Update(run->sightings.data() + step.first_sighting,
                                       static_cast<int>(step.sighting_count), rng);
      const PoseBelief b = pf.Estimate();
      StepRecord r;
      r.step = k;
      FillRecord(step, truth, b.mean, b.covariance, &r);
      r.measurements_used = u.sightings.used;
      r.measurements_rejected = u.sightings.rejected;
      r.resampled = u.resampled;
      r.recovered = u.recovered;
      r.ess = u.ess;
      r.particles = pf.particles().size();
      metrics.Add(r);
      if (trace != nullptr) trace->OnStep(r);
    }
    return metrics.Finish();
  }
  bool has_truth() const override { return source_->has_truth(); }
  std::uint64_t CostPerTrial() const override {
    const auto run = source_->Generate(0, 0);  // every trial's run has the path's step count
    return run ? run->steps.size() * static_cast<std::uint64_t>(params_.particles) : 0;
  }

 private:
  std::shared_ptr<const PlanarSource> source_;
  ParticleFilterParams params_;
  FreeSpace free_space_;
};

class EkfTrialRunner final : public TrialRunner {
 public:
  EkfTrialRunner(std::shared_ptr<const PlanarSource> source, const PlanarEkfParams& p)
      : source_(std::move(source)), params_(p) {}

  TrialOutcome Run(const TrialContext& ctx, StepSink* trace) const override {
    const std::shared_ptr<const PlanarRun> run = source_->Generate(ctx.seed, ctx.trial);
    if (run == nullptr || run->steps.empty()) return EmptyRunOutcome();
    PlanarEkf ekf(params_, source_->beacons(), source_->camera_in_base());
    ekf.Init(FirstPose(*run));
    TrialMetricsBuilder metrics(PlanarLostRule());
    const bool truth = source_->has_truth();
    for (std::size_t k = 0; k < run->steps.size(); ++k) {
      const PlanarStep& step = run->steps[k];
      if (k > 0) ekf.Predict(run->steps[k - 1], step);
      const EkfUpdateReport u = ekf.Update(run->sightings.data() + step.first_sighting,
                                           static_cast<int>(step.sighting_count));
      StepRecord r;
      r.step = k;
      FillRecord(step, truth, ekf.mean(), ekf.covariance(), &r);
      r.measurements_used = u.used;
      r.measurements_rejected = u.rejected;
      if (u.nis_dof > 0) {
        r.nis = u.nis;
        r.nis_dof = u.nis_dof;
      }
      metrics.Add(r);
      if (trace != nullptr) trace->OnStep(r);
    }
    return metrics.Finish();
  }
  bool has_truth() const override { return source_->has_truth(); }
  std::uint64_t CostPerTrial() const override {
    const auto run = source_->Generate(0, 0);
    return run ? run->steps.size() : 0;
  }

 private:
  std::shared_ptr<const PlanarSource> source_;
  PlanarEkfParams params_;
};

}  // namespace

LostRule PlanarLostRule() {
  LostRule rule;
  rule.threshold_m = 1.0;
  rule.tail_steps = 20;
  rule.converged_within_m = 0.5;
  return rule;
}

std::shared_ptr<const TrialRunner> MakePlanarParticleTrialRunner(
    std::shared_ptr<const PlanarSource> source, const ParticleFilterParams& params) {
  return std::make_shared<ParticleTrialRunner>(std::move(source), params);
}

std::shared_ptr<const TrialRunner> MakePlanarEkfTrialRunner(
    std::shared_ptr<const PlanarSource> source, const PlanarEkfParams& params) {
  return std::make_shared<EkfTrialRunner>(std::move(source), params);
}

}  // namespace mcb
