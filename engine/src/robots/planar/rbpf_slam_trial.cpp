// rbpf-slam trials (rbpf_slam_trial.h).
#include "mcb/robots/planar/rbpf_slam_trial.h"

#include <cmath>
#include <vector>

#include "mcb/core/angle.h"
#include "mcb/core/random.h"
#include "mcb/estimator/robot_lost_rule.h"
#include "mcb/robots/planar/laser_simulator.h"
#include "mcb/robots/planar/log_odds_map.h"
#include "mcb/stats/step_record.h"
#include "mcb/stats/trajectory_error.h"
#include "robots/planar/mapping_trial_support.h"

namespace mcb {
namespace {

class RbpfSlamTrialRunner final : public TrialRunner {
 public:
  RbpfSlamTrialRunner(std::shared_ptr<const PlanarSource> source, RbpfSlamTrialParams params)
      : source_(std::move(source)),
        params_(params),
        laser_(*source_->laser()),
        truth_cells_(TruthMapCells(laser_.world())) {}

  TrialOutcome Run(const TrialContext& ctx, StepSink* trace) const override {
    const std::shared_ptr<const PlanarRun> run = source_->Generate(ctx.seed, ctx.trial);
    if (run == nullptr || run->steps.empty()) return ErrorOutcome("the planar run has no steps");
    const std::vector<PlanarStep>& steps = run->steps;
    std::vector<Pose2> odometry(steps.size());
    for (std::size_t k = 0; k < steps.size(); ++k) odometry[k] = steps[k].odom;

    const LaserParams& lp = laser_.params();
    RbpfSlam slam(laser_.world().geometry(), params_.slam, laser_.beam_angles_rad(), lp.max_range_m,
                  odometry[0], odometry[0], MakeStream(ctx.seed, ctx.trial, Purpose::kFilter));
    std::vector<double> ranges(laser_.beam_angles_rad().size());
    std::vector<Pose2> truth_at_scan;
    const double scan_dt_s = 1.0 / lp.rate_hz;
    std::uint32_t scan = 0;
    TrialMetricsBuilder metrics(RobotLostRule(Robot::kPlanar));
    std::vector<TimedPose2> truth_path, pose_path;
    for (std::size_t k = 0; k < steps.size(); ++k) {
      TakeScansUpToStep(steps, odometry, k, scan_dt_s, &scan, [&](std::uint32_t j, const Pose2& truth, const Pose2& odom) {
        laser_.Scan(truth, ctx.seed, ctx.trial, j, ranges);
        truth_at_scan.push_back(truth);
        slam.AddScan(j, odom, ranges);
      });
      const PlanarStep& step = steps[k];
      slam.Feed(step.odom);
      const Pose2 est = slam.Estimate(step.odom);
      StepRecord r = PoseStepRecord(k, step, est, source_->has_truth() && step.reference_valid);
      r.particles = params_.slam.particles;
      if (r.has_truth) {
        const Pose2& t = step.reference;
        truth_path.push_back({step.time_s, t.x_m, t.y_m, t.heading_rad});
        pose_path.push_back({step.time_s, est.x_m, est.y_m, est.heading_rad});
      }
      metrics.Add(r);
      if (trace != nullptr) trace->OnStep(r);
    }
    TrialOutcome out = metrics.Finish();

    const RbpfSlam::Particle& best = slam.Best();
    std::vector<TimedPose2> truth_scans, slam_scans;
    std::vector<MapScan> path_scans;
    for (const SlamPathNode& n : slam.BestPath()) {
      const Pose2& t = truth_at_scan[n.scan];
      const double time_s = n.scan * scan_dt_s;
      truth_scans.push_back({time_s, t.x_m, t.y_m, t.heading_rad});
      slam_scans.push_back({time_s, n.pose.x_m, n.pose.y_m, n.pose.heading_rad});
      path_scans.push_back({n.scan, t, n.pose});
    }
    const GridGeometry& g = best.map.geometry();
    std::vector<double> probability;
    if (params_.alignment == MapAlignment::kTrajectory && source_->has_truth()) {
      // The particle's map is its processed scans integrated at its path's poses, in order.
      AlignMapScans(&path_scans);
      LogOddsMap aligned(laser_.world(), params_.slam.mapper);
      for (const MapScan& m : path_scans) {
        laser_.Scan(m.truth, ctx.seed, ctx.trial, m.scan, ranges);
        aligned.Integrate(m.pose, ranges, laser_.beam_angles_rad(), lp.max_range_m);
      }
      probability = aligned.Probabilities();
    } else {
      probability = best.map.Probabilities();
    }
    SetMapMetrics(CompareMaps(truth_cells_, probability, g.width, g.height, g.resolution_m, params_.thresholds), &out);
    if (trace != nullptr) trace->OnMap(MakeTrialMap(g, probability, params_.thresholds));
    auto set = [&out](Metric m, double v) { out.metrics[static_cast<std::size_t>(m)] = v; };
    set(Metric::kAteRmse, AbsoluteTrajectoryRmse(truth_path, pose_path));
    set(Metric::kRpeRmse, RelativePoseRmse(truth_path, pose_path, params_.rpe_delta_s));
    set(Metric::kRelationError, source_->has_truth() ? RelationError(truth_scans, slam_scans, lp.max_range_m)
                                                      : std::nan(""));
    set(Metric::kResamples, static_cast<double>(slam.resamples()));
    if (slam.processed_scans() > 1)
      set(Metric::kEssMean, slam.ess_sum() / static_cast<double>(slam.processed_scans() - 1));
    return out;
  }
  bool has_truth() const override { return source_->has_truth(); }
  std::uint64_t CostPerTrial() const override {
    const auto run = source_->Generate(0, 0);
    return run ? run->steps.size() * static_cast<std::uint64_t>(params_.slam.particles) : 0;
  }

 private:
  std::shared_ptr<const PlanarSource> source_;
  RbpfSlamTrialParams params_;
  const LaserSimulator& laser_;  // owned by source_
  std::vector<MapCell> truth_cells_;
};

}  // namespace

Expected<std::shared_ptr<const TrialRunner>> MakeRbpfSlamTrialRunner(
    std::shared_ptr<const PlanarSource> source, const RbpfSlamTrialParams& params) {
  if (source->laser() == nullptr)
    return InputError{"/scenario/source",
                      "filter type \"rbpf-slam\" maps laser scans; the scenario's source has no "
                      "\"laser\" (a simulated source with \"map\" and \"laser\": {...})"};
  return std::shared_ptr<const TrialRunner>(std::make_shared<RbpfSlamTrialRunner>(std::move(source), params));
}

}  // namespace mcb
