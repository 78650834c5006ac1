// Posterior Cramer-Rao bound of the planar simulators (the model and its choices:
// planar_crlb.h). Recursion: Tichavsky, Muravchik and Nehorai (1998), Eq. (21), in the covariance
// form of stats/pcrlb.h. Odometry increments: Thrun, Burgard and Fox, Probabilistic Robotics
// (2005), Table 5.6 (the simulator's noise model).
#include "mcb/robots/planar/planar_crlb.h"

#include <algorithm>
#include <cmath>

#include "mcb/core/angle.h"
#include "mcb/robots/planar/odometry_increment.h"

namespace mcb {
namespace {

using Matrix3 = Eigen::Matrix3d;

// The first pose is given to every estimator (planar_crlb.h).
Matrix3 InitialCovariance() { return Matrix3::Zero(); }

// F = J_(x (+) d)_x at x for the relative motion d (planar_types.h Compose).
Matrix3 ComposeJacobianX(const Pose2& x, const Pose2& d) {
  const double c = std::cos(x.heading_rad), s = std::sin(x.heading_rad);
  Matrix3 F = Matrix3::Identity();
  F(0, 2) = -s * d.x_m - c * d.y_m;
  F(1, 2) = c * d.x_m - s * d.y_m;
  return F;
}

// Rotates the position rows of J_d_u (relative motion by its parameters) into the map frame
// at heading `heading_rad`: J_(x (+) d)_u.
Eigen::Matrix<double, 3, Eigen::Dynamic> ToMap(double heading_rad, Eigen::Matrix<double, 3, Eigen::Dynamic> J) {
  const double c = std::cos(heading_rad), s = std::sin(heading_rad);
  for (Eigen::Index j = 0; j < J.cols(); ++j) {
    const double a = J(0, j), b = J(1, j);
    J(0, j) = c * a - s * b;
    J(1, j) = s * a + c * b;
  }
  return J;
}

StepBound ToStepBound(const Matrix3& B) {
  return {std::sqrt(std::max(0.0, B(0, 0) + B(1, 1))), std::sqrt(std::max(0.0, B(2, 2)))};
}

}  // namespace

Eigen::Vector3d CameraSighting(const Pose2& base, const Pose2& camera_in_base, const Pose2& beacon,
                               Eigen::Matrix3d* J_z_x) {
  const double c = std::cos(base.heading_rad), s = std::sin(base.heading_rad);
  // Camera position p_c = p + Rot(theta) c_xy; d = beacon - p_c.
  const double ox = c * camera_in_base.x_m - s * camera_in_base.y_m;
  const double oy = s * camera_in_base.x_m + c * camera_in_base.y_m;
  const double dx = beacon.x_m - base.x_m - ox, dy = beacon.y_m - base.y_m - oy;
  const double r2 = dx * dx + dy * dy, r = std::sqrt(r2);
  const double cam_heading = base.heading_rad + camera_in_base.heading_rad;
  const Eigen::Vector3d z(r, AngleDiff(std::atan2(dy, dx), cam_heading),
                          AngleDiff(beacon.heading_rad, cam_heading));
  // J_d_p = -I, J_d_theta = -dRot/dtheta c_xy = (oy, -ox).
  const double ddx_dth = oy, ddy_dth = -ox;
  Matrix3& J = *J_z_x;
  J.setZero();
  J(0, 0) = -dx / r;
  J(0, 1) = -dy / r;
  J(0, 2) = (dx * ddx_dth + dy * ddy_dth) / r;
  // bearing = atan2(dy, dx) - theta - c_theta: d atan2 / d(dx, dy) = (-dy, dx) / r^2.
  J(1, 0) = dy / r2;
  J(1, 1) = -dx / r2;
  J(1, 2) = (-dy * ddx_dth + dx * ddy_dth) / r2 - 1.0;
  J(2, 2) = -1.0;  // orientation = beacon heading - theta - c_theta
  return z;
}

std::vector<StepBound> PlanarSimulatorBound(const PlanarRun& run, const BeaconMap& beacons,
                                            const PlanarNoiseModel& m, const Pose2& camera_in_base,
                                            std::uint64_t end_step) {
  const std::size_t n = run.steps.size();
  std::vector<StepBound> out(n);
  Pcrlb<3> bound(InitialCovariance());
  const double rb = 1.0 + m.rotation_bias, tb = 1.0 + m.translation_bias;
  for (std::size_t k = 0; k < n && k < end_step; ++k) {
    const PlanarStep& step = run.steps[k];
    if (k > 0) {
      const Pose2& from = run.steps[k - 1].reference;
      // The simulator's decomposition and noise (planar_simulator.cpp): the filters' rule, the
      // sigmas at the reported (biased) increment, in the filters' (unbiased) units.
      const OdometryIncrement u = DecomposeOdometry(from, step.reference);
      const Pose2 d = RecomposeRelativeMotion(u);
      Eigen::Matrix<double, 3, Eigen::Dynamic> J_d_u(3, 3);  // columns rot1, trans, rot2
      J_d_u << -u.trans_m * std::sin(u.rot1_rad), std::cos(u.rot1_rad), 0.0,  //
          u.trans_m * std::cos(u.rot1_rad), std::sin(u.rot1_rad), 0.0,        //
          1.0, 0.0, 1.0;
      const double r1 = rb * rb * u.rot1_rad * u.rot1_rad, r2 = rb * rb * u.rot2_rad * u.rot2_rad;
      const double t2 = tb * tb * u.trans_m * u.trans_m;
      const Eigen::Vector3d var((m.alpha1 * r1 + m.alpha2 * t2) / (rb * rb),
                                (m.alpha3 * t2 + m.alpha4 * (r1 + r2)) / (tb * tb),
                                (m.alpha1 * r2 + m.alpha2 * t2) / (rb * rb));
      const Eigen::Matrix<double, 3, Eigen::Dynamic> G = ToMap(from.heading_rad, J_d_u);
      bound.Predict(ComposeJacobianX(from, d), G * var.asDiagonal() * G.transpose());
    }
    for (std::uint32_t j = 0; j < step.sighting_count; ++j) {
      const Beacon* b = beacons.Find(run.sightings[step.first_sighting + j].id);
      if (b == nullptr) continue;
      Matrix3 H;
      const double r = CameraSighting(step.reference, camera_in_base, b->pose, &H)[0];
      const double sr = m.range_sigma.At(r), sb = m.bearing_sigma.At(r), so = m.orientation_sigma.At(r);
      const Eigen::Vector3d W(1.0 / (sr * sr), 1.0 / (sb * sb),
                              run.sighting_kind == SightingKind::kPose ? 1.0 / (so * so) : 0.0);
      bound.AddInformation<3>(H, W);
    }
    out[k] = ToStepBound(bound.bound());
  }
  return out;
}

std::vector<StepBound> MrclamSimulatorBound(const PlanarRun& run, const BeaconMap& beacons,
                                            const MrclamNoiseFit& noise) {
  const std::size_t n = run.steps.size();
  std::vector<StepBound> out(n);
  Pcrlb<3> bound(InitialCovariance());
  const VelocityOdometryNoise& q = noise.odometry;
  // A 5-sigma outlier carries 1/25 of the information (planar_crlb.h).
  const double range_share = 1.0 - noise.range_outlier_fraction + noise.range_outlier_fraction / 25.0;
  const double bearing_share = 1.0 - noise.bearing_outlier_fraction + noise.bearing_outlier_fraction / 25.0;
  for (std::size_t k = 0; k < n; ++k) {
    const PlanarStep& step = run.steps[k];
    if (k > 0) {
      // The simulator's odometry from k-1 to k: displacement along the mean heading and turn.
      const PlanarStep& p = run.steps[k - 1];
      const Pose2& a = p.reference;
      const Pose2& b = step.reference;
      const double dt = step.time_s - p.time_s;
      const double turn = AngleDiff(b.heading_rad, a.heading_rad), hm = a.heading_rad + 0.5 * turn;
      const double disp = std::cos(hm) * (b.x_m - a.x_m) + std::sin(hm) * (b.y_m - a.y_m);
      const double ch = std::cos(0.5 * turn), sh = std::sin(0.5 * turn);
      const Pose2 d{disp * ch, disp * sh, turn};
      Eigen::Matrix<double, 3, Eigen::Dynamic> J_d_u(3, 2);  // columns displacement, turn
      J_d_u << ch, -0.5 * disp * sh,  //
          sh, 0.5 * disp * ch,        //
          0.0, 1.0;
      const double sd = q.DisplacementSigma(0.0, std::max(0.0, dt)), st = q.TurnSigma(0.0, std::max(0.0, dt));
      const Eigen::Vector2d var(sd * sd, st * st);
      const Eigen::Matrix<double, 3, Eigen::Dynamic> G = ToMap(a.heading_rad, J_d_u);
      bound.Predict(ComposeJacobianX(a, d), G * var.asDiagonal() * G.transpose());
    }
    for (std::uint32_t j = 0; j < step.sighting_count; ++j) {
      const Beacon* b = beacons.Find(run.sightings[step.first_sighting + j].id);
      if (b == nullptr) continue;
      Matrix3 H;
      const double r = CameraSighting(step.reference, Pose2{}, b->pose, &H)[0];
      const double sr = noise.range_sigma_per_m * std::max(r, 1.0), sb = noise.bearing_sigma_rad;
      bound.AddInformation<3>(H, Eigen::Vector3d(range_share / (sr * sr), bearing_share / (sb * sb), 0.0));
    }
    out[k] = ToStepBound(bound.bound());
  }
  return out;
}

}  // namespace mcb
