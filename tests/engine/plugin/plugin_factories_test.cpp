#include "mcb/plugin/plugin_factories.h"

#include <gtest/gtest.h>

#include <csignal>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "mcb/robots/planar/occupancy_grid.h"
#include "mcb/plugin/host_api.h"
#include "mcb/plugin/plugin_library.h"

namespace mcb {
namespace {

std::shared_ptr<const PluginEstimator> TestEstimator(const std::string& plugin,
                                                     const std::string& type) {
  const auto path = std::filesystem::path(MCB_TEST_PLUGIN_DIR) / plugin / (plugin + ".so");
  auto loaded = LoadPluginLibrary(path);
  EXPECT_TRUE(loaded.ok()) << Describe(loaded.error());
  if (!loaded.ok()) return nullptr;
  for (const auto& e : loaded->estimators)
    if (e->type == type) return e;
  ADD_FAILURE() << plugin << " has no estimator " << type;
  return nullptr;
}

// Two beacons and a 3 x 2 grid with 4 free cells.
struct PlanarWorld {
  BeaconMap map;
  OccupancyGrid grid{3, 2, 0.5, -1.0, -1.0,
                     {OccupancyGrid::Cell::kFree, OccupancyGrid::Cell::kOccupied,
                      OccupancyGrid::Cell::kFree, OccupancyGrid::Cell::kFree,
                      OccupancyGrid::Cell::kUnknown, OccupancyGrid::Cell::kFree}};
  PlanarScenarioInfo info;
  PlanarWorld() {
    map.beacons.push_back(Beacon{4, Pose2{1.0, 2.0, 0.0}, Eigen::Matrix3d::Identity()});
    map.beacons.push_back(Beacon{7, Pose2{-1.0, 0.5, 1.0}, Eigen::Matrix3d::Identity()});
    info.beacons = &map;
    info.grid = &grid;
    info.init_pose = Pose2{0.5, 0.5, 0.1};
  }
};

PlanarStepInput OdometryStep(std::uint64_t k, const PlanarSightingInput* sightings,
                             std::uint32_t n) {
  PlanarStepInput in;
  in.index = k;
  in.time_s = 0.1 * static_cast<double>(k);
  in.dt_s = k == 0 ? 0.0 : 0.1;
  in.odom = Pose2{0.1 * static_cast<double>(k), -0.2, 0.3};
  in.sightings = sightings;
  in.sighting_count = n;
  return in;
}

TEST(PluginPlanarFactory, AnEstimatorReturningTheOdometryGivesItsPoseAndSeesTheScenario) {
  auto def = TestEstimator("good", "odom-echo");
  ASSERT_NE(def, nullptr);
  PlanarWorld world;
  Rng filter = MakeStream(1, 0, Purpose::kFilter), init = MakeStream(1, 0, Purpose::kInit);
  auto factory = MakePluginPlanarFactory(def, {0.5, 0.0, 0.0, 3.0});
  auto made = factory(world.info, EstimatorStreams{&filter, &init, 0});
  ASSERT_NE(made.estimator, nullptr) << made.error;
  const PlanarSightingInput sightings[2] = {{4, SightingKind::kPose, 1, 0, 0, 1, 0},
                                            {7, SightingKind::kRangeBearing, NAN, NAN, NAN, 2, 1}};
  for (std::uint64_t k = 0; k < 4; ++k) {
    Belief b;
    const std::uint32_t n = static_cast<std::uint32_t>(k % 3);
    const StepStatus status = made.estimator->Step(OdometryStep(k, sightings, n), &b);
    ASSERT_TRUE(status.ok) << status.message;
    EXPECT_DOUBLE_EQ(b.mean[0], 0.1 * static_cast<double>(k));
    EXPECT_DOUBLE_EQ(b.mean[1], -0.2);
    EXPECT_DOUBLE_EQ(b.mean[2], 0.3);
    EXPECT_DOUBLE_EQ(b.covariance(1, 1), 0.25);
    EXPECT_EQ(b.covariance(0, 1), 0.0);
    EXPECT_EQ(b.measurements_used, static_cast<int>(n));
    EXPECT_EQ(b.nis, n == 0 ? 0.0 : n == 1 ? 4.0 : 11.0);
    EXPECT_EQ(b.ess, 2.0);          // beacons
    EXPECT_EQ(b.particles, 4);      // free cells
    EXPECT_EQ(b.measurements_rejected, -1);  // not reported: the host's pre-fill
  }
}

TEST(PluginPlanarFactory, PassesEnumParametersAsTheirIndex) {
  auto def = TestEstimator("good", "odom-echo");
  ASSERT_NE(def, nullptr);
  PlanarWorld world;
  Rng filter = MakeStream(1, 0, Purpose::kFilter), init = MakeStream(1, 0, Purpose::kInit);
  auto made = MakePluginPlanarFactory(def, {0.5, 1.0, 0.0, 3.0})(
      world.info, EstimatorStreams{&filter, &init, 0});
  ASSERT_NE(made.estimator, nullptr) << made.error;
  Belief b;
  ASSERT_TRUE(made.estimator->Step(OdometryStep(2, nullptr, 0), &b).ok);
  EXPECT_EQ(b.mean[0], 0.0);  // mode "zero"
}

TEST(PluginPlanarFactory, DrawsFromTheHostStreamsDeterministically) {
  auto def = TestEstimator("good", "rng-echo");
  ASSERT_NE(def, nullptr);
  PlanarWorld world;
  auto factory = MakePluginPlanarFactory(def, {});
  auto run = [&](std::uint64_t trial) {
    Rng filter = MakeStream(9, trial, Purpose::kFilter), init = MakeStream(9, trial, Purpose::kInit);
    auto made = factory(world.info, EstimatorStreams{&filter, &init, trial});
    EXPECT_NE(made.estimator, nullptr) << made.error;
    std::vector<double> draws;
    for (std::uint64_t k = 0; k < 3; ++k) {
      Belief b;
      EXPECT_TRUE(made.estimator->Step(OdometryStep(k, nullptr, 0), &b).ok);
      draws.insert(draws.end(), {b.mean[0], b.mean[1], b.mean[2], b.nis});
    }
    return draws;
  };
  const auto a = run(3), b = run(3), other = run(4);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, other);
  // Exactly what the host's Rng gives for the same key, in the plugin's order.
  Rng filter = MakeStream(9, 3, Purpose::kFilter), init = MakeStream(9, 3, Purpose::kInit);
  std::vector<double> expected;
  for (int k = 0; k < 3; ++k) {
    const double u = filter.Uniform(), n = filter.Normal(), i = init.Uniform();
    double two[2];
    filter.FillNormal(two, 2);
    expected.insert(expected.end(), {u, n, i, two[0]});
  }
  EXPECT_EQ(a, expected);
}

TEST(PluginPlanarFactory, AStepThrowingACppExceptionFailsTheStepInsteadOfTheProcess) {
  auto def = TestEstimator("throws", "throws");
  ASSERT_NE(def, nullptr);
  PlanarWorld world;
  Rng filter = MakeStream(1, 0, Purpose::kFilter), init = MakeStream(1, 0, Purpose::kInit);
  auto made = MakePluginPlanarFactory(def, {})(world.info, EstimatorStreams{&filter, &init, 0});
  ASSERT_NE(made.estimator, nullptr) << made.error;
  Belief b;
  const StepStatus status = made.estimator->Step(OdometryStep(12, nullptr, 0), &b);
  EXPECT_FALSE(status.ok);
  EXPECT_EQ(status.message, "throws: step 12: threw an exception across the C ABI");
}

TEST(PluginPlanarFactory, ReturnsANanCovarianceFaithfully) {
  auto def = TestEstimator("nan_cov", "nan-cov");
  ASSERT_NE(def, nullptr);
  PlanarWorld world;
  Rng filter = MakeStream(1, 0, Purpose::kFilter), init = MakeStream(1, 0, Purpose::kInit);
  auto made = MakePluginPlanarFactory(def, {})(world.info, EstimatorStreams{&filter, &init, 0});
  ASSERT_NE(made.estimator, nullptr) << made.error;
  Belief b;
  EXPECT_TRUE(made.estimator->Step(OdometryStep(0, nullptr, 0), &b).ok);
  EXPECT_TRUE(std::isnan(b.covariance(1, 1)));
  EXPECT_EQ(b.covariance(0, 0), 0.01);
}

TEST(PluginPlanarFactory, AWrongNumberOfParameterValuesFailsTheTrial) {
  auto def = TestEstimator("good", "odom-echo");
  ASSERT_NE(def, nullptr);
  PlanarWorld world;
  Rng filter = MakeStream(1, 0, Purpose::kFilter), init = MakeStream(1, 0, Purpose::kInit);
  auto made = MakePluginPlanarFactory(def, {0.5})(world.info, EstimatorStreams{&filter, &init, 0});
  EXPECT_EQ(made.estimator, nullptr);
  EXPECT_EQ(made.error, "odom-echo: create: 1 parameter values for its 4 parameters");
}

// The service tests' crash plugin really crashes, and at the step its parameter names.
TEST(PluginPlanarFactoryDeathTest, SegvAtStepSegfaultsAtThatStep) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  auto def = TestEstimator("segv_at_step", "segv-at-step");
  ASSERT_NE(def, nullptr);
  PlanarWorld world;
  Rng filter = MakeStream(1, 0, Purpose::kFilter), init = MakeStream(1, 0, Purpose::kInit);
  auto made = MakePluginPlanarFactory(def, {2.0})(world.info, EstimatorStreams{&filter, &init, 0});
  ASSERT_NE(made.estimator, nullptr) << made.error;
  Belief b;
  EXPECT_TRUE(made.estimator->Step(OdometryStep(0, nullptr, 0), &b).ok);
  EXPECT_TRUE(made.estimator->Step(OdometryStep(1, nullptr, 0), &b).ok);
  EXPECT_EXIT(made.estimator->Step(OdometryStep(2, nullptr, 0), &b),
              testing::KilledBySignal(SIGSEGV), "");
}

// Hand-made estimators for the create() failure paths.
mcb_status CreateFails(const mcb_create_args*, void**, mcb_error* err) {
  SetPluginError(err, "bad prior");
  return MCB_ERROR;
}
mcb_status CreateThrows(const mcb_create_args*, void**, mcb_error*) {
  throw std::runtime_error("oops");
}
mcb_status StepOk(void*, const void*, mcb_belief*, mcb_error*) { return MCB_OK; }
void DestroyNothing(void*) {}

TEST(PluginPlanarFactory, ACreateErrorOrExceptionFailsTheTrialWithTheTypeName) {
  PluginEstimator e;
  e.type = "hand-made";
  e.robot = "planar";
  e.create = &CreateFails;
  e.step = &StepOk;
  e.destroy = &DestroyNothing;
  PlanarWorld world;
  Rng filter = MakeStream(1, 0, Purpose::kFilter), init = MakeStream(1, 0, Purpose::kInit);
  auto made = MakePluginPlanarFactory(std::make_shared<const PluginEstimator>(e), {})(
      world.info, EstimatorStreams{&filter, &init, 0});
  EXPECT_EQ(made.estimator, nullptr);
  EXPECT_EQ(made.error, "hand-made: create: bad prior");
  e.create = &CreateThrows;
  made = MakePluginPlanarFactory(std::make_shared<const PluginEstimator>(e), {})(
      world.info, EstimatorStreams{&filter, &init, 0});
  EXPECT_EQ(made.error, "hand-made: create: threw an exception across the C ABI");
}

RailModels SonarOnlyModels() {
  RailModels models;
  for (auto& s : models.sensors) {  // unusable
    s.usable_lo_m = 1.0;
    s.usable_hi_m = 0.0;
  }
  RailSensorModel& sonar1 = models.sensors[0];
  sonar1.curve = RailCurve::kPolynomial;
  sonar1.params = {0.1, 2.0};  // h = 0.1 + 2 x
  sonar1.sigma0 = 0.05;
  sonar1.usable_lo_m = 0.2;
  sonar1.usable_hi_m = 3.0;
  models.motion.wall_stop_m = 0.15;
  return models;
}

TEST(PluginRailFactory, AnEstimatorSeesTheScenarioAndEvaluatesTheHostsSensorModels) {
  auto def = TestEstimator("good", "rail-echo");
  ASSERT_NE(def, nullptr);
  const RailModels models = SonarOnlyModels();
  RailScenarioInfo info;
  info.models = &models;
  info.init_x_m = 1.0;
  info.init_sigma_m = 0.1;
  Rng filter = MakeStream(1, 0, Purpose::kFilter), init = MakeStream(1, 0, Purpose::kInit);
  auto made = MakePluginRailFactory(def, {})(info, EstimatorStreams{&filter, &init, 0});
  ASSERT_NE(made.estimator, nullptr) << made.error;
  RailStepInput in;
  in.index = 1;
  in.dt_s = 0.5;
  in.model_speed_mps = 0.2;
  Belief b;
  const StepStatus status = made.estimator->Step(in, &b);
  ASSERT_TRUE(status.ok) << status.message;
  EXPECT_DOUBLE_EQ(b.mean[0], 1.1);
  EXPECT_DOUBLE_EQ(b.mean[1], 0.1 + 2.0 * 1.1);  // h(x)
  EXPECT_DOUBLE_EQ(b.covariance(0, 0), 0.01);
  EXPECT_DOUBLE_EQ(b.nis, 0.05);  // sigma(x)
  EXPECT_DOUBLE_EQ(b.ess, 0.15);  // wall stop
}

TEST(PluginRailFactory, AStepErrorIsPrefixedByTypeAndStep) {
  auto def = TestEstimator("good", "rail-echo");
  ASSERT_NE(def, nullptr);
  RailModels models = SonarOnlyModels();
  models.sensors[0].usable_hi_m = 0.0;  // now unusable: rail_sensor_eval fails
  RailScenarioInfo info;
  info.models = &models;
  Rng filter = MakeStream(1, 0, Purpose::kFilter), init = MakeStream(1, 0, Purpose::kInit);
  auto made = MakePluginRailFactory(def, {})(info, EstimatorStreams{&filter, &init, 0});
  ASSERT_NE(made.estimator, nullptr) << made.error;
  RailStepInput in;
  in.index = 5;
  Belief b;
  const StepStatus status = made.estimator->Step(in, &b);
  EXPECT_FALSE(status.ok);
  EXPECT_EQ(status.message, "rail-echo: step 5: sonar1 is not usable");
}

TEST(HostApi, RailSensorEvalRefusesABadSensorIndex) {
  const RailModels models = SonarOnlyModels();
  double h = 0, dh = 0, sigma = 0;
  EXPECT_EQ(HostApi().rail_sensor_eval(&models, 0, 1.0, &h, &dh, &sigma), MCB_OK);
  EXPECT_DOUBLE_EQ(dh, 2.0);
  EXPECT_EQ(HostApi().rail_sensor_eval(&models, 6, 1.0, &h, &dh, &sigma), MCB_ERROR);
  EXPECT_EQ(HostApi().rail_sensor_eval(&models, -1, 1.0, &h, &dh, &sigma), MCB_ERROR);
  EXPECT_EQ(HostApi().rail_sensor_eval(&models, 2, 1.0, &h, &dh, &sigma), MCB_ERROR);  // unusable
}

TEST(HostApi, ErrorMessagesAreTruncatedToTheCapacity) {
  mcb_error err{};
  SetPluginError(&err, std::string(2000, 'x'));
  EXPECT_EQ(PluginErrorText(err).size(), std::size_t{MCB_ERROR_CAPACITY - 1});
  std::memset(err.message, 'y', sizeof err.message);  // not terminated by the plugin
  EXPECT_EQ(PluginErrorText(err).size(), std::size_t{MCB_ERROR_CAPACITY});
}

}  // namespace
}  // namespace mcb
