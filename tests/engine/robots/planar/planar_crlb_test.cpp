// The planar simulators' posterior Cramer-Rao bound (robots/planar/planar_crlb.h): the sighting
// Jacobian against central differences, the closed form of a static range-bearing-orientation
// problem, and the bound as trials report it (lab-sim carries it, lab-recorded does not, the
// kidnapped run's bound ends at the kidnap, and it is the same whatever the estimator).
#include "mcb/robots/planar/planar_crlb.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mcb/core/data_cache.h"
#include "mcb/core/data_root.h"
#include "mcb/runner/trial.h"
#include "mcb/stats/trial_metrics.h"
#include "robots/planar/planar_point.h"
#include "runner/point_builder.h"

namespace mcb {
namespace {

TEST(PlanarCrlb, CameraSightingJacobianMatchesCentralDifferences) {
  const Pose2 base{1.0, -0.5, 0.7}, camera{0.12, -0.03, 0.05}, beacon{3.0, 1.5, -2.0};
  Eigen::Matrix3d J;
  CameraSighting(base, camera, beacon, &J);
  constexpr double h = 1e-6;
  for (int c = 0; c < 3; ++c) {
    Pose2 lo = base, hi = base;
    double* l = c == 0 ? &lo.x_m : c == 1 ? &lo.y_m : &lo.heading_rad;
    double* u = c == 0 ? &hi.x_m : c == 1 ? &hi.y_m : &hi.heading_rad;
    *l -= h;
    *u += h;
    Eigen::Matrix3d unused;
    const Eigen::Vector3d d = (CameraSighting(hi, camera, beacon, &unused) - CameraSighting(lo, camera, beacon, &unused)) / (2 * h);
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(J(r, c), d[r], 1e-7) << "row " << r << " column " << c;
  }
}

// A robot at rest sees one beacon n times. In (radial, tangential, heading) coordinates the
// information of one sighting is (1/sr^2) e_r e_r' + (1/sb^2) [0, 1/r, -1] [0, 1/r, -1]' +
// (1/so^2) e_h e_h', whose inverse is diag(sr^2, r^2 (sb^2 + so^2), so^2): n sightings divide it
// by n (the prior is made negligible).
TEST(PlanarCrlb, StaticRangeBearingOrientationMatchesTheClosedForm) {
  const double sr = 0.05, sb = 0.02, so = 0.1;
  const Pose2 base{0.0, 0.0, 0.3};
  const Pose2 beacon{3.0 * std::cos(0.3 + 0.4), 3.0 * std::sin(0.3 + 0.4), 1.0};  // r = 3, bearing 0.4
  constexpr int n = 25;
  Pcrlb<3> bound(Eigen::Matrix3d::Identity() * 1e8);
  for (int k = 0; k < n; ++k) {
    bound.Predict(Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Zero());
    Eigen::Matrix3d H;
    CameraSighting(base, Pose2{}, beacon, &H);
    bound.AddInformation<3>(H, Eigen::Vector3d(1 / (sr * sr), 1 / (sb * sb), 1 / (so * so)));
  }
  const double a = 0.3 + 0.4;  // direction of the beacon in the map frame
  const Eigen::Vector2d radial(std::cos(a), std::sin(a)), tangential(-std::sin(a), std::cos(a));
  const Eigen::Matrix2d Bp = bound.bound().topLeftCorner<2, 2>();
  EXPECT_NEAR(radial.dot(Bp * radial), sr * sr / n, 1e-9);
  EXPECT_NEAR(tangential.dot(Bp * tangential), 9.0 * (sb * sb + so * so) / n, 1e-9);
  EXPECT_NEAR(radial.dot(Bp * tangential), 0.0, 1e-9);
  EXPECT_NEAR(bound.bound()(2, 2), so * so / n, 1e-9);
}

nlohmann::json LabScenario(const char* type, nlohmann::json events = nullptr) {
  nlohmann::json s = {{"robot", "planar"},
                      {"source",
                       {{"type", type},
                        {std::string(type) == "recorded" ? "run" : "path", "enmt482/planar/data.csv"},
                        {"beacons", "enmt482/planar/beacon_map.csv"},
                        {"map", "enmt482/lab-map/map.yaml"}}}};
  if (!events.is_null()) s["events"] = events;
  return s;
}

class BoundSink : public StepSink {
 public:
  void OnStep(const StepRecord& r) override { bound.push_back(r.bound_position_sigma_m); heading.push_back(r.bound_heading_sigma_rad); }
  std::vector<double> bound, heading;
};

TrialOutcome RunOne(const nlohmann::json& scenario, const nlohmann::json& filter, std::uint64_t trial,
                    BoundSink* sink) {
  auto root = DataRoot::Find("");
  EXPECT_TRUE(root.ok());
  DataCache cache;
  BuildContext ctx{*root, cache};
  auto runner = BuildPlanarPoint(scenario, filter, ctx);
  EXPECT_TRUE(runner.ok()) << (runner.ok() ? "" : Describe(runner.error()));
  if (!runner.ok()) return ErrorOutcome("not built");
  TrialOutcome o = (*runner)->Run(TrialContext{2026, trial}, sink);
  EXPECT_FALSE(o.error) << o.error_message;
  return o;
}

TEST(PlanarCrlb, SimulatedRunsCarryTheBoundAndItDependsOnTheWorldOnly) {
  BoundSink ekf_sink, pf_sink;
  const TrialOutcome ekf = RunOne(LabScenario("simulated"), {{"type", "ekf"}}, 0, &ekf_sink);
  const TrialOutcome pf = RunOne(LabScenario("simulated"), {{"type", "particle"}, {"particles", 200}}, 0, &pf_sink);
  ASSERT_GT(ekf_sink.bound.size(), 1000u);
  EXPECT_EQ(ekf_sink.bound, pf_sink.bound);  // the same world, the same bound, bit for bit
  EXPECT_EQ(ekf_sink.heading, pf_sink.heading);
  for (double b : ekf_sink.bound) ASSERT_TRUE(std::isfinite(b) && b >= 0.0);  // 0 at the given first pose
  const double crlb = ekf.Get(Metric::kCrlbPositionRmse);
  EXPECT_EQ(crlb, pf.Get(Metric::kCrlbPositionRmse));
  EXPECT_GT(crlb, 0.0);
  EXPECT_DOUBLE_EQ(ekf.Get(Metric::kEfficiency), ekf.Get(Metric::kPositionRmse) / crlb);
  // A bound on the expected squared error, so one trial beats it only by that trial's noise:
  // a mean of ~2000 squared errors correlated over about a hundred steps (~20 independent
  // chunks) has a relative spread near sqrt(2/20) = 0.3, its root about 0.16.
  EXPECT_GT(ekf.Get(Metric::kEfficiency), 0.6);
  EXPECT_GT(pf.Get(Metric::kEfficiency), 0.6);
  // A different trial sees a different sighting schedule, so a different bound.
  BoundSink other;
  RunOne(LabScenario("simulated"), {{"type", "ekf"}}, 1, &other);
  EXPECT_NE(other.bound, ekf_sink.bound);
}

TEST(PlanarCrlb, RecordedRunsHaveNoBound) {
  BoundSink sink;
  const TrialOutcome o = RunOne(LabScenario("recorded"), {{"type", "ekf"}}, 0, &sink);
  EXPECT_TRUE(std::isfinite(o.Get(Metric::kPositionRmse)));
  EXPECT_TRUE(std::isnan(o.Get(Metric::kCrlbPositionRmse)));
  EXPECT_TRUE(std::isnan(o.Get(Metric::kEfficiency)));
  for (double b : sink.bound) ASSERT_TRUE(std::isnan(b));
}

TEST(PlanarCrlb, TheKidnappedRunsBoundEndsAtTheKidnap) {
  const nlohmann::json kidnap = {{{"type", "kidnap"}, {"step", 1500}, {"to_step", 600}}};
  BoundSink sink, plain;
  RunOne(LabScenario("simulated", kidnap), {{"type", "ekf"}}, 0, &sink);
  RunOne(LabScenario("simulated"), {{"type", "ekf"}}, 0, &plain);
  ASSERT_GT(sink.bound.size(), 1500u);
  for (std::size_t k = 0; k < sink.bound.size(); ++k) {
    if (k < 1500) {
      ASSERT_EQ(sink.bound[k], plain.bound[k]) << "step " << k;  // the same world up to the kidnap
    } else {
      ASSERT_TRUE(std::isnan(sink.bound[k])) << "step " << k;
    }
  }
}

nlohmann::json Mrclam(const char* type) {
  nlohmann::json source = {{"type", type}, {"format", "mrclam"}, {"dataset", "utias-mrclam/dataset6"},
                           {"subject", 3}, {"duration_s", 120}};
  // The bound is for independent errors: the simulator's serially correlated sightings and
  // slowly varying odometry error are switched off (mrclam_source_builder.h).
  if (std::string(type) == "simulated") {
    source["sighting_correlation"] = false;
    source["odometry_correlation"] = false;
  }
  return {{"robot", "planar"}, {"source", source}};
}

TEST(PlanarCrlb, MrclamSimulatorCarriesTheBoundAndTheRecordingDoesNot) {
  BoundSink sim, recorded;
  // The simulator draws independent errors here (Mrclam above), so the EKF weighs them as
  // independent (fitted_correlation false: the recorded robots' serial correlation is not in
  // this world).
  const TrialOutcome s =
      RunOne(Mrclam("simulated"), {{"type", "ekf"}, {"fitted_correlation", false}}, 0, &sim);
  const TrialOutcome r = RunOne(Mrclam("recorded"), {{"type", "ekf"}}, 0, &recorded);
  ASSERT_GT(sim.bound.size(), 1000u);
  for (double b : sim.bound) ASSERT_TRUE(std::isfinite(b) && b >= 0.0);  // 0 at the given first pose
  for (double b : recorded.bound) ASSERT_TRUE(std::isnan(b));
  EXPECT_GT(s.Get(Metric::kCrlbPositionRmse), 0.0);
  std::printf("  mrclam-sim EKF: efficiency %.3f\n", s.Get(Metric::kEfficiency));
  EXPECT_GT(s.Get(Metric::kEfficiency), 0.9);
  EXPECT_TRUE(std::isnan(r.Get(Metric::kEfficiency)));
  // The default simulated world draws serially correlated errors, which the bound does not
  // count: no bound there, as on a recording.
  nlohmann::json correlated = Mrclam("simulated");
  correlated["source"].erase("sighting_correlation");
  correlated["source"].erase("odometry_correlation");
  BoundSink none;
  const TrialOutcome c = RunOne(correlated, {{"type", "ekf"}}, 0, &none);
  for (double b : none.bound) ASSERT_TRUE(std::isnan(b));
  EXPECT_TRUE(std::isnan(c.Get(Metric::kEfficiency)));
}

}  // namespace
}  // namespace mcb
