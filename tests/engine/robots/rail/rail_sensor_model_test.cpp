// Jacobians of every rail sensor model against central differences: dh/dx (used by the EKF)
// and dh/dp (used by the fits), on the models calibrated from the recorded data.
#include "mcb/robots/rail/rail_sensor_model.h"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "mcb/robots/rail/calib/rail_calibration.h"
#include "mcb/core/data_root.h"

namespace mcb {
namespace {

const RailModels& Fitted() {
  static const RailModels models = [] {
    auto root = DataRoot::Find("");
    auto c = ReadRailLog(root->dir() / "enmt482/rail/calibration.csv", "calibration.csv");
    auto t = ReadRailLog(root->dir() / "enmt482/rail/training1.csv", "training1.csv");
    return *CalibrateRail(*c, *t, {});
  }();
  return models;
}

class RailSensorJacobian : public ::testing::TestWithParam<int> {};

TEST_P(RailSensorJacobian, MatchesCentralDifferencesOverTheUsableRange) {
  const RailSensorModel& m = Fitted().sensors[GetParam()];
  ASSERT_LT(m.usable_lo_m, m.usable_hi_m) << RailSensorName(m.sensor);
  constexpr double kH = 1e-6;
  for (int i = 0; i <= 50; ++i) {
    const double x = m.usable_lo_m + (m.usable_hi_m - m.usable_lo_m) * i / 50.0;
    const double numeric = (m.Predict(x + kH) - m.Predict(x - kH)) / (2 * kH);
    // Central differences are O(h^2) accurate; 1e-5 relative covers the IR curves' curvature.
    EXPECT_NEAR(m.JacobianX(x), numeric, 1e-5 * (1 + std::abs(numeric)))
        << RailSensorName(m.sensor) << " at x = " << x;
    std::vector<double> J(m.params.size());
    EvalRailCurveParamJacobian(m.curve, m.params, x, J.data());
    for (std::size_t j = 0; j < m.params.size(); ++j) {
      std::vector<double> hi = m.params, lo = m.params;
      hi[j] += kH;
      lo[j] -= kH;
      const double d = (EvalRailCurve(m.curve, hi, x) - EvalRailCurve(m.curve, lo, x)) / (2 * kH);
      EXPECT_NEAR(J[j], d, 1e-5 * (1 + std::abs(d))) << RailSensorName(m.sensor) << " p" << j;
    }
  }
}

// The column forms (simulator, bound) give the scalar functions' bits, also off the usable range
// and at odd lengths (the vector loops' remainders).
TEST_P(RailSensorJacobian, ColumnFormsAreTheScalarFunctionsBitForBit) {
  const RailSensorModel& m = Fitted().sensors[GetParam()];
  std::vector<double> x;
  for (int i = 0; i <= 300; ++i) x.push_back(-0.5 + 6.0 * i / 299.0 + 1e-3 * (i % 7));
  for (std::size_t n : {x.size(), std::size_t{1}, std::size_t{7}}) {
    std::vector<double> h(n), slope(n), sigma(n);
    m.PredictColumn(x.data(), h.data(), n);
    m.JacobianXColumn(x.data(), slope.data(), n);
    m.SigmaColumn(x.data(), sigma.data(), n);
    for (std::size_t k = 0; k < n; ++k) {
      const double want[] = {m.Predict(x[k]), m.JacobianX(x[k]), m.Sigma(x[k])};
      const double got[] = {h[k], slope[k], sigma[k]};
      for (int f = 0; f < 3; ++f)
        EXPECT_EQ(std::memcmp(&want[f], &got[f], sizeof(double)), 0)
            << RailSensorName(m.sensor) << " function " << f << " at x = " << x[k];
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EverySensor, RailSensorJacobian, ::testing::Range(0, kRailSensorCount),
                         [](const ::testing::TestParamInfo<int>& p) {
                           return std::string(RailSensorName(static_cast<RailSensor>(p.param)));
                         });

TEST(RailCalibration, DetectsTheSonar2DelayOfAboutFourTenthsOfASecond) {
  const RailModels& m = Fitted();
  EXPECT_NEAR(m.sensors[static_cast<int>(RailSensor::kSonar2)].delay_s, 0.4, 0.1);
  EXPECT_LT(m.sensors[static_cast<int>(RailSensor::kSonar1)].delay_s, 0.15);
}

TEST(RailCalibration, FitsSonar1NearIdentityAndFindsItsOutliers) {
  const RailSensorModel& s1 = Fitted().sensors[static_cast<int>(RailSensor::kSonar1)];
  EXPECT_NEAR(s1.Predict(1.0), 1.0, 0.03);
  EXPECT_NEAR(s1.JacobianX(1.5), 1.0, 0.05);
  EXPECT_GT(s1.outlier_rate, 0.1);   // the knock-off HC-SR04 drops about 1 in 5 readings
  EXPECT_LT(s1.outlier_rate, 0.3);
  EXPECT_LT(s1.Sigma(1.0), 0.01);
}

TEST(RailCalibration, MotionGainIsASlipBelowOne) {
  const RailMotionModel& mm = Fitted().motion;
  EXPECT_GT(mm.gain, 0.8);
  EXPECT_LT(mm.gain, 0.95);
  EXPECT_GT(mm.q_m2_per_s, 0.0);
  EXPECT_GT(mm.gm_sigma_mps, 0.0);
}

}  // namespace
}  // namespace mcb
