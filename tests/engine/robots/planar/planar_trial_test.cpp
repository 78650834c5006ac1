// The planar trial loop runs any PlanarEstimator: it hands each step's input (dt, sightings with
// range and bearing, the run's own records) to the estimator, and fails the trial, not the job,
// on an error status or an unusable belief.
#include "mcb/robots/planar/planar_trial.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace mcb {
namespace {

class ThreeStepSource final : public PlanarSource {
 public:
  ThreeStepSource() {
    map_.beacons.push_back({7, {2.0, 0.0, 0.0}, Eigen::Matrix3d::Zero()});
    auto run = std::make_shared<PlanarRun>();
    for (int k = 0; k < 3; ++k) {
      PlanarStep s;
      s.time_s = 0.5 * k;
      s.reference = {0.1 * k, 0.0, 0.0};
      s.reference_valid = true;
      s.odom = s.reference;
      s.first_sighting = static_cast<std::uint32_t>(run->sightings.size());
      s.sighting_count = 1;
      run->sightings.push_back({7, 3.0, 4.0, 0.0});
      run->steps.push_back(s);
    }
    run_ = run;
  }
  std::shared_ptr<const PlanarRun> Generate(std::uint64_t, std::uint64_t) const override {
    return run_;
  }
  const BeaconMap& beacons() const override { return map_; }
  const OccupancyGrid* grid() const override { return nullptr; }
  Pose2 camera_in_base() const override { return {}; }
  bool has_truth() const override { return true; }

 private:
  BeaconMap map_;
  std::shared_ptr<const PlanarRun> run_;
};

enum class Fault { kNone, kStatus, kNanMean, kAsymmetric };

struct Seen {
  std::vector<PlanarStepInput> inputs;
  std::vector<PlanarSightingInput> sightings;
  bool had_raw = true;
};

class ScriptedEstimator final : public PlanarEstimator {
 public:
  ScriptedEstimator(Fault fault, Seen* seen) : fault_(fault), seen_(seen) {}
  StepStatus Step(const PlanarStepInput& in, Belief* out) override {
    seen_->inputs.push_back(in);
    for (std::uint32_t j = 0; j < in.sighting_count; ++j) seen_->sightings.push_back(in.sightings[j]);
    seen_->had_raw &= in.raw_step != nullptr && in.raw_sightings != nullptr;
    out->mean = {in.odom.x_m, in.odom.y_m, in.odom.heading_rad};
    out->covariance = Eigen::Matrix3d::Identity() * 0.01;
    if (in.index == 1) {
      if (fault_ == Fault::kStatus) return StepStatus::Error("sensor model diverged");
      if (fault_ == Fault::kNanMean) out->mean[1] = std::numeric_limits<double>::quiet_NaN();
      if (fault_ == Fault::kAsymmetric) out->covariance(0, 1) = 0.005;
    }
    return StepStatus::Ok();
  }

 private:
  Fault fault_;
  Seen* seen_;
};

TrialOutcome RunWith(Fault fault, Seen* seen) {
  const auto runner = MakePlanarTrialRunner(
      std::make_shared<ThreeStepSource>(),
      [fault, seen](const PlanarScenarioInfo&, const EstimatorStreams&) {
        return MadeEstimator<PlanarEstimator>{std::make_unique<ScriptedEstimator>(fault, seen), ""};
      },
      1);
  TrialContext ctx;
  return runner->Run(ctx, nullptr);
}

TEST(PlanarTrial, GivesEveryStepDtSightingsWithRangeAndBearingAndTheRawRecords) {
  Seen seen;
  const TrialOutcome out = RunWith(Fault::kNone, &seen);
  EXPECT_FALSE(out.error) << out.error_message;
  ASSERT_EQ(seen.inputs.size(), 3u);
  EXPECT_EQ(seen.inputs[0].dt_s, 0.0);
  EXPECT_DOUBLE_EQ(seen.inputs[2].dt_s, 0.5);
  ASSERT_EQ(seen.sightings.size(), 3u);
  EXPECT_EQ(seen.sightings[0].id, 7);
  EXPECT_EQ(seen.sightings[0].kind, SightingKind::kPose);
  EXPECT_DOUBLE_EQ(seen.sightings[0].range_m, 5.0);
  EXPECT_DOUBLE_EQ(seen.sightings[0].bearing_rad, std::atan2(4.0, 3.0));
  EXPECT_TRUE(seen.had_raw);
}

TEST(PlanarTrial, AnErrorStatusFailsTheTrialWithItsMessage) {
  Seen seen;
  const TrialOutcome out = RunWith(Fault::kStatus, &seen);
  EXPECT_TRUE(out.error);
  EXPECT_NE(out.error_message.find("sensor model diverged"), std::string::npos);
}

TEST(PlanarTrial, ANonFiniteMeanFailsTheTrial) {
  Seen seen;
  const TrialOutcome out = RunWith(Fault::kNanMean, &seen);
  EXPECT_TRUE(out.error);
  EXPECT_NE(out.error_message.find("non-finite mean"), std::string::npos);
}

TEST(PlanarTrial, AnAsymmetricCovarianceFailsTheTrial) {
  Seen seen;
  const TrialOutcome out = RunWith(Fault::kAsymmetric, &seen);
  EXPECT_TRUE(out.error);
  EXPECT_NE(out.error_message.find("not symmetric"), std::string::npos);
}

}  // namespace
}  // namespace mcb
