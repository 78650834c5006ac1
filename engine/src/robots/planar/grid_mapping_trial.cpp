// Grid-mapping trials (grid_mapping_trial.h).
#include "mcb/robots/planar/grid_mapping_trial.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mcb/core/angle.h"
#include "mcb/estimator/robot_lost_rule.h"
#include "mcb/robots/planar/laser_simulator.h"
#include "mcb/robots/planar/occupancy_grid.h"
#include "mcb/stats/step_record.h"
#include "mcb/stats/trajectory_error.h"
#include "robots/planar/mapping_trial_support.h"

namespace mcb {
namespace {

class GridMappingTrialRunner final : public TrialRunner {
 public:
  GridMappingTrialRunner(std::shared_ptr<const PlanarSource> source, GridMappingParams params,
                         std::shared_ptr<const TrialRunner> estimator)
      : source_(std::move(source)),
        estimator_(std::move(estimator)),
        params_(params),
        laser_(*source_->laser()),
        truth_cells_(TruthMapCells(laser_.world())) {}

  TrialOutcome Run(const TrialContext& ctx, StepSink* trace) const override {
    const std::shared_ptr<const PlanarRun> run = source_->Generate(ctx.seed, ctx.trial);
    if (run == nullptr || run->steps.empty()) return ErrorOutcome("the planar run has no steps");
    const std::vector<PlanarStep>& steps = run->steps;

    // The pose source at every step; with an estimator, its trial (records forwarded to trace).
    std::vector<Pose2> poses(steps.size());
    TrialOutcome out;
    if (params_.pose_source == MapPoseSource::kEstimate) {
      class Collect final : public StepSink {
       public:
        Collect(std::vector<Pose2>* p, StepSink* next) : poses_(p), next_(next) {}
        void OnStep(const StepRecord& r) override {
          if (r.step < poses_->size()) (*poses_)[r.step] = {r.estimate[0], r.estimate[1], r.estimate[2]};
          ++count_;
          if (next_ != nullptr) next_->OnStep(r);
        }
        std::size_t count_ = 0;

       private:
        std::vector<Pose2>* poses_;
        StepSink* next_;
      } collect(&poses, trace);
      out = estimator_->Run(ctx, &collect);
      if (out.error) return ErrorOutcome("estimator: " + out.error_message);
      if (collect.count_ != steps.size())
        return ErrorOutcome("estimator: reported " + std::to_string(collect.count_) + " steps of " +
                            std::to_string(steps.size()));
    } else {
      TrialMetricsBuilder metrics(RobotLostRule(Robot::kPlanar));
      for (std::size_t k = 0; k < steps.size(); ++k) {
        const PlanarStep& step = steps[k];
        const Pose2 est = params_.pose_source == MapPoseSource::kTruth ? step.reference : step.odom;
        poses[k] = est;
        const StepRecord r = PoseStepRecord(k, step, est, source_->has_truth() && step.reference_valid);
        metrics.Add(r);
        if (trace != nullptr) trace->OnStep(r);
      }
      out = metrics.Finish();
    }

    // The map: scans every 1 / rate_hz s, poses interpolated between the steps around them.
    const double scan_dt_s = 1.0 / laser_.params().rate_hz;
    const double max_range_m = laser_.params().max_range_m;
    std::uint32_t scan = 0;
    std::vector<TimedPose2> truth_path, pose_path;
    std::vector<MapScan> scans;
    truth_path.reserve(steps.size());
    pose_path.reserve(steps.size());
    for (std::size_t k = 0; k < steps.size(); ++k) {
      TakeScansUpToStep(steps, poses, k, scan_dt_s, &scan, [&](std::uint32_t j, const Pose2& truth, const Pose2& pose) {
        scans.push_back({j, truth, pose});
      });
      const PlanarStep& step = steps[k];
      if (source_->has_truth() && step.reference_valid) {
        const Pose2& t = step.reference;
        truth_path.push_back({step.time_s, t.x_m, t.y_m, t.heading_rad});
        pose_path.push_back({step.time_s, poses[k].x_m, poses[k].y_m, poses[k].heading_rad});
      }
    }
    if (params_.alignment == MapAlignment::kTrajectory && params_.pose_source != MapPoseSource::kTruth &&
        source_->has_truth())
      AlignMapScans(&scans);
    LogOddsMap map(laser_.world(), params_.mapper);
    std::vector<double> ranges(laser_.beam_angles_rad().size());
    for (const MapScan& m : scans) {
      laser_.Scan(m.truth, ctx.seed, ctx.trial, m.scan, ranges);
      map.Integrate(m.pose, ranges, laser_.beam_angles_rad(), max_range_m);
    }
    const std::vector<double> probability = map.Probabilities();
    const MapScores s = CompareMaps(truth_cells_, probability, map.width(), map.height(),
                                    map.resolution_m(), params_.thresholds);
    if (trace != nullptr) trace->OnMap(MakeTrialMap(map.geometry(), probability, params_.thresholds));
    SetMapMetrics(s, &out);
    auto set = [&out](Metric m, double v) { out.metrics[static_cast<std::size_t>(m)] = v; };
    set(Metric::kAteRmse, AbsoluteTrajectoryRmse(truth_path, pose_path));
    set(Metric::kRpeRmse, RelativePoseRmse(truth_path, pose_path, params_.rpe_delta_s));
    return out;
  }
  bool has_truth() const override { return source_->has_truth(); }
  std::uint64_t CostPerTrial() const override {
    if (estimator_ != nullptr) return estimator_->CostPerTrial();
    const auto run = source_->Generate(0, 0);
    return run ? run->steps.size() : 0;
  }

 private:
  std::shared_ptr<const PlanarSource> source_;
  std::shared_ptr<const TrialRunner> estimator_;  // kEstimate only
  GridMappingParams params_;
  const LaserSimulator& laser_;  // owned by source_
  std::vector<MapCell> truth_cells_;
};

}  // namespace

Expected<std::shared_ptr<const TrialRunner>> MakeGridMappingTrialRunner(
    std::shared_ptr<const PlanarSource> source, const GridMappingParams& params,
    std::shared_ptr<const TrialRunner> estimator) {
  if (source->laser() == nullptr)
    return InputError{"/scenario/source",
                      "filter type \"grid-mapping\" maps laser scans; the scenario's source has no "
                      "\"laser\" (a simulated source with \"map\" and \"laser\": {...})"};
  MCB_ASSERT((params.pose_source == MapPoseSource::kEstimate) == (estimator != nullptr),
             "an estimator exactly for the pose source kEstimate");
  return std::shared_ptr<const TrialRunner>(
      std::make_shared<GridMappingTrialRunner>(std::move(source), params, std::move(estimator)));
}

}  // namespace mcb
