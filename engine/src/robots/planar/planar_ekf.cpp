// EKF localisation with known correspondences: Thrun, Burgard & Fox, Probabilistic Robotics
// (2005), Table 7.2 (measurement update, Eqs. 7.14-7.17), with the odometry increment of
// Table 5.6 as the control (G = dg/dx, V = dg/du, M = diag of the increment variances) and the
// Joseph-form covariance update (Bar-Shalom, Li & Kirubarajan 2001, Eq. 5.2.3-18).
#include "mcb/robots/planar/planar_ekf.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "mcb/core/angle.h"

namespace mcb {

namespace {

// The update with the first D measurement rows; false (and no change) when NIS > gate.
template <int D>
bool Correct(const Eigen::Matrix3d& H_full, const Eigen::Vector3d& nu_full,
             const Eigen::Vector3d& R_full, double gate, Eigen::Vector3d* x, Eigen::Matrix3d* P,
             double* nis) {
  const Eigen::Matrix<double, D, 3> H = H_full.topRows<D>();
  const Eigen::Matrix<double, D, 1> nu = nu_full.head<D>();
  const Eigen::Matrix<double, D, D> R = R_full.head<D>().asDiagonal();
  const Eigen::Matrix<double, D, D> S = H * *P * H.transpose() + R;
  const Eigen::Matrix<double, D, D> S_inv = S.inverse();
  *nis = nu.dot(S_inv * nu);
  if (!(*nis <= gate)) return false;
  const Eigen::Matrix<double, 3, D> K = *P * H.transpose() * S_inv;
  *x += K * nu;
  (*x)[2] = WrapAngle((*x)[2]);
  const Eigen::Matrix3d I_KH = Eigen::Matrix3d::Identity() - K * H;
  *P = I_KH * *P * I_KH.transpose() + K * R * K.transpose();
  return true;
}

// Velocity odometry's arc (planar_motion_model.h, VelocityOdometryNoise): u = (d, turn) with
// x += d cos(hm), y += d sin(hm), h += turn, hm = h + turn / 2; G = dg/dx, V = dg/du.
struct ArcJacobians {
  ArcJacobians(double d, double hm) : c(std::cos(hm)), s(std::sin(hm)) {
    G(0, 2) = -d * s;
    G(1, 2) = d * c;
    V << c, -0.5 * d * s,  //
        s, 0.5 * d * c,    //
        0.0, 1.0;
  }
  double c, s;
  Eigen::Matrix3d G = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 3, 2> V;
};

}  // namespace

PlanarEkf::PlanarEkf(const PlanarEkfParams& params, const BeaconMap& map,
                     const Pose2& camera_in_base)
    : params_(params), map_(map), camera_in_base_(camera_in_base) {}

void PlanarEkf::Init(const Pose2& pose) {
  x_ = Eigen::Vector3d(pose.x_m, pose.y_m, pose.heading_rad);
  const auto& s = params_.init_sigma;
  P_ = Eigen::Vector3d(s[0] * s[0], s[1] * s[1], s[2] * s[2]).asDiagonal();
  error_ids_.clear();
  const int d = LeadStates();
  extras_ = Eigen::VectorXd::Zero(d);
  P_px_ = Eigen::MatrixXd::Zero(3, d);
  P_xx_ = Eigen::MatrixXd::Identity(d, d);  // the drift's stationary unit variance
}

int PlanarEkf::DriftStates() const {
  return params_.heading_drift_state && params_.drift_sigma_radps > 0.0 ? 1 : 0;
}

int PlanarEkf::CameraStates() const {
  return params_.camera_range_state &&
                 (params_.camera_offset_sigma_m > 0.0 || params_.camera_scale_sigma > 0.0)
             ? 2
             : 0;
}

int PlanarEkf::OdometryStates() const {
  return params_.odometry_state && (params_.v_scale_sigma > 0.0 || params_.w_scale_sigma > 0.0 ||
                                    params_.turn_per_m_sigma > 0.0)
             ? 3
             : 0;
}

bool PlanarEkf::Predict(const PlanarStep& prev, const PlanarStep& cur) {
  const double dt_s = std::max(0.0, cur.time_s - prev.time_s);
  if (std::isfinite(prev.odom_v_mps)) {
    // Velocity odometry: the arc of ArcJacobians, its noise per unit time.
    const VelocityOdometryNoise& q = params_.motion.rate;
    const double d = q.Displacement(prev.odom_v_mps, prev.odom_w_radps, dt_s);
    const double turn = q.Turn(prev.odom_v_mps, prev.odom_w_radps, dt_s);
    const double sd_d = q.DisplacementSigma(prev.odom_v_mps, dt_s);
    const double sd_turn = q.TurnSigma(prev.odom_w_radps, dt_s);
    const Eigen::Vector2d M(sd_d * sd_d, sd_turn * sd_turn);
    if (DriftStates() > 0 || OdometryStates() > 0)
      return PredictWithDrift(prev.odom_v_mps, prev.odom_w_radps, d, turn, M, dt_s);
    const ArcJacobians a(d, x_[2] + 0.5 * turn);
    const Eigen::Matrix3d& G = a.G;
    x_[0] += d * a.c;
    x_[1] += d * a.s;
    x_[2] = WrapAngle(x_[2] + turn);
    P_ = G * P_ * G.transpose() + a.V * M.asDiagonal() * a.V.transpose();
    PropagateErrors(G, dt_s);
    return true;
  }
  const MotionModelParams& m = params_.motion;
  const OdometryIncrement reading = DecomposeOdometry(prev.odom, cur.odom);
  OdometryIncrement inc = RemoveOdometryBias(reading, m.odometry);
  const OdometryNoise& on = m.odometry;
  bool use_odometry = m.type == MotionModelType::kOdometry ||
                      (m.type == MotionModelType::kCombined &&
                       OdometryAgreesWithCommands(inc, prev.v_cmd_mps, prev.w_cmd_radps, dt_s, m));
  double var_r1, var_t, var_r2;
  if (use_odometry) {
    const OdometrySigmas sd = CorrectedOdometrySigmas(reading, on);
    var_r1 = sd.rot1_rad * sd.rot1_rad;
    var_t = sd.trans_m * sd.trans_m;
    var_r2 = sd.rot2_rad * sd.rot2_rad;
  } else {
    // The commanded arc as an increment, with the velocity model's noise over dt.
    const VelocityNoise& vn = m.velocity;
    const double v = prev.v_cmd_mps, w = prev.w_cmd_radps;
    inc = {0.5 * w * dt_s, v * dt_s, 0.5 * w * dt_s};
    const double sd_v = (std::sqrt(vn.alpha1 * v * v + vn.alpha2 * w * w) + vn.v_floor_mps) * dt_s;
    const double sd_w = (std::sqrt(vn.alpha3 * v * v + vn.alpha4 * w * w) + vn.w_floor_radps) * dt_s;
    var_t = sd_v * sd_v;
    var_r1 = var_r2 = 0.25 * sd_w * sd_w;
  }
  const double h1 = x_[2] + inc.rot1_rad;
  const double c = std::cos(h1), s = std::sin(h1), t = inc.trans_m;
  Eigen::Matrix3d G = Eigen::Matrix3d::Identity();
  G(0, 2) = -t * s;
  G(1, 2) = t * c;
  Eigen::Matrix3d V;
  V << -t * s, c, 0.0,  //
      t * c, s, 0.0,    //
      1.0, 0.0, 1.0;
  const Eigen::Vector3d M(var_r1, var_t, var_r2);
  x_[0] += t * c;
  x_[1] += t * s;
  x_[2] = WrapAngle(h1 + inc.rot2_rad);
  P_ = G * P_ * G.transpose() + V * M.asDiagonal() * V.transpose();
  PropagateErrors(G, dt_s);
  return use_odometry;
}

bool PlanarEkf::PredictWithDrift(double v, double w, double d_model, double turn,
                                 const Eigen::Vector2d& M, double dt_s) {
  // The heading rate carries a slowly varying bias b = drift_sigma d, d a unit-variance AR(1)
  // with time constant drift_time_s (extras_[0]): turn = odometry turn + b dt. Re-linearised at
  // the turn with the bias; its Jacobian is V's turn column times drift_sigma dt. The odometry
  // states (o = their first index) add sigma_v c_v v dt to the displacement and sigma_w c_w w dt
  // + sigma_t c_t d to the turn.
  const int drift = DriftStates(), o = DriftStates() + CameraStates();
  const double b = drift > 0 ? params_.drift_sigma_radps * extras_[0] : 0.0;
  double d = d_model, turn_b = turn + b * dt_s;
  const double vdt = v * dt_s, wdt = w * dt_s;
  if (OdometryStates() > 0) {
    d += params_.v_scale_sigma * extras_[o] * vdt;
    turn_b += params_.w_scale_sigma * extras_[o + 1] * wdt +
              (params_.turn_per_m_sigma * extras_[o + 2] + params_.motion.rate.turn_per_m) *
                  (d - d_model);
    turn_b += params_.turn_per_m_sigma * extras_[o + 2] * d_model;
  }
  const ArcJacobians a(d, x_[2] + 0.5 * turn_b);
  const Eigen::Matrix3d& G = a.G;
  const Eigen::Matrix<double, 3, 2>& V = a.V;
  const double c = a.c, s = a.s;
  const Eigen::Index m = extras_.size();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, m);  // d pose / d extras
  if (drift > 0) J.col(0) = V.col(1) * (params_.drift_sigma_radps * dt_s);
  if (OdometryStates() > 0) {
    const double tpm = params_.motion.rate.turn_per_m + params_.turn_per_m_sigma * extras_[o + 2];
    J.col(o) = (V.col(0) + tpm * V.col(1)) * (params_.v_scale_sigma * vdt);
    J.col(o + 1) = V.col(1) * (params_.w_scale_sigma * wdt);
    J.col(o + 2) = V.col(1) * (params_.turn_per_m_sigma * d);
  }
  x_[0] += d * c;
  x_[1] += d * s;
  x_[2] = WrapAngle(x_[2] + turn_b);
  const Eigen::Matrix3d GPJ = G * P_px_ * J.transpose();
  P_ = G * P_ * G.transpose() + GPJ + GPJ.transpose() + J * P_xx_ * J.transpose() +
       V * M.asDiagonal() * V.transpose();
  P_px_ = G * P_px_ + J * P_xx_;  // decayed with the extras below
  PropagateErrors(Eigen::Matrix3d::Identity(), dt_s);
  return true;
}

void PlanarEkf::PropagateErrors(const Eigen::Matrix3d& G, double dt_s) {
  if (extras_.size() == 0) return;
  const SightingCorrelation& c = params_.sensor.correlation;
  const double q_r = std::exp(-dt_s / std::max(c.range_time_s, 1e-9));
  const double q_b = std::exp(-dt_s / std::max(c.bearing_time_s, 1e-9));
  const Eigen::Index m = extras_.size();
  const int drift = DriftStates(), d = LeadStates();
  Eigen::VectorXd q(m);
  if (drift > 0) q[0] = std::exp(-dt_s / std::max(params_.drift_time_s, 1e-9));
  const double q_cam = params_.camera_time_s > 0.0 ? std::exp(-dt_s / params_.camera_time_s) : 1.0;
  for (int j = drift; j < drift + CameraStates(); ++j) q[j] = q_cam;
  const double q_odo =
      params_.odometry_state_time_s > 0.0 ? std::exp(-dt_s / params_.odometry_state_time_s) : 1.0;
  for (int j = drift + CameraStates(); j < d; ++j) q[j] = q_odo;
  for (Eigen::Index j = d; j < m; j += 2) {
    q[j] = q_r;
    q[j + 1] = q_b;
  }
  extras_ = extras_.cwiseProduct(q);
  P_px_ = (G * P_px_) * q.asDiagonal();
  P_xx_ = q.asDiagonal() * P_xx_ * q.asDiagonal();
  P_xx_.diagonal() += (1.0 - q.array().square()).matrix();
}

int PlanarEkf::ErrorIndex(int id) {
  for (std::size_t j = 0; j < error_ids_.size(); ++j)
    if (error_ids_[j] == id) return LeadStates() + static_cast<int>(2 * j);
  const Eigen::Index m = extras_.size();
  error_ids_.push_back(id);
  extras_.conservativeResize(m + 2);
  extras_.tail<2>().setZero();
  P_px_.conservativeResize(3, m + 2);
  P_px_.rightCols<2>().setZero();
  P_xx_.conservativeResize(m + 2, m + 2);
  P_xx_.rightCols<2>().setZero();
  P_xx_.bottomRows<2>().setZero();
  P_xx_.bottomRightCorner<2, 2>().setIdentity();  // the stationary unit variance
  return static_cast<int>(m);
}

bool PlanarEkf::UpdateWithErrors(const Eigen::Matrix3d& H_pose, const Eigen::Vector3d& nu_pose,
                                 const Eigen::Vector3d& R_full, int dim, int id, double range_m,
                                 double* nis) {
  // The sighting is pose + h c + white (landmark_error_state.h): h = sigma sqrt(f), white
  // variance sigma^2 (1 - f), for range and bearing; the orientation row (dim 3) is white.
  // Without correlation as state (drift only) the sighting is pose + white.
  const SightingCorrelation& c = params_.sensor.correlation;
  const bool with_errors = c.AsState();
  const int j = with_errors ? ErrorIndex(id) : -1;
  const Eigen::Index m = extras_.size(), n = 3 + m;
  const double f_r = with_errors ? std::clamp(c.range_fraction, 0.0, 1.0) : 0.0;
  const double f_b = with_errors ? std::clamp(c.bearing_fraction, 0.0, 1.0) : 0.0;
  Eigen::VectorXd x(n);
  x << x_, extras_;
  Eigen::MatrixXd P(n, n);
  P.topLeftCorner<3, 3>() = P_;
  P.topRightCorner(3, m) = P_px_;
  P.bottomLeftCorner(m, 3) = P_px_.transpose();
  P.bottomRightCorner(m, m) = P_xx_;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(dim, n);
  H.leftCols<3>() = H_pose.topRows(dim);
  Eigen::VectorXd nu = nu_pose.head(dim);
  Eigen::VectorXd r = R_full.head(dim);
  if (with_errors) {
    H(0, 3 + j) = std::sqrt(R_full[0] * f_r);
    H(1, 3 + j + 1) = std::sqrt(R_full[1] * f_b);
    nu[0] -= H(0, 3 + j) * extras_[j];
    nu[1] = WrapAngle(nu[1] - H(1, 3 + j + 1) * extras_[j + 1]);
    r[0] *= std::max(1.0 - f_r, 1e-6);
    r[1] *= std::max(1.0 - f_b, 1e-6);
  }
  if (CameraStates() > 0) {  // range + offset + scale (r - centre)
    const int o = DriftStates();
    H(0, 3 + o) = params_.camera_offset_sigma_m;
    H(0, 3 + o + 1) = params_.camera_scale_sigma * (range_m - params_.camera_range_centre_m);
    nu[0] -= H(0, 3 + o) * extras_[o] + H(0, 3 + o + 1) * extras_[o + 1];
  }
  const Eigen::MatrixXd R = r.asDiagonal();
  const Eigen::MatrixXd S = H * P * H.transpose() + R;
  const Eigen::MatrixXd S_inv = S.inverse();
  *nis = nu.dot(S_inv * nu);
  if (!(*nis <= params_.gate_nis)) return false;
  const Eigen::MatrixXd K = P * H.transpose() * S_inv;
  x += K * nu;
  const Eigen::MatrixXd I_KH = Eigen::MatrixXd::Identity(n, n) - K * H;
  P = I_KH * P * I_KH.transpose() + K * R * K.transpose();
  x_ = x.head<3>();
  x_[2] = WrapAngle(x_[2]);
  extras_ = x.tail(m);
  P_ = P.topLeftCorner<3, 3>();
  P_px_ = P.topRightCorner(3, m);
  P_xx_ = P.bottomRightCorner(m, m);
  return true;
}

EkfUpdateReport PlanarEkf::Update(const BeaconSighting* sightings, int count, double time_s) {
  EkfUpdateReport rep;
  const BeaconSensorParams& sp = params_.sensor;
  const double cx = camera_in_base_.x_m, cy = camera_in_base_.y_m;
  for (int k = 0; k < count; ++k) {
    const BeaconSighting& z = sightings[k];
    const Beacon* b = UsableBeacon(sp, map_, z);
    const double r_obs = SightingRange(z);
    if (b == nullptr) {
      ++rep.rejected;
      continue;
    }
    const int dim = sp.use_orientation ? 3 : 2;
    const double th = x_[2], c = std::cos(th), s = std::sin(th);
    // Camera position p_c = p + R(th) c_xy and its derivative in th.
    const double pcx = x_[0] + c * cx - s * cy, pcy = x_[1] + s * cx + c * cy;
    const double dpcx_dth = -s * cx - c * cy, dpcy_dth = c * cx - s * cy;
    const double dx = b->pose.x_m - pcx, dy = b->pose.y_m - pcy;
    const double q = dx * dx + dy * dy, r = std::sqrt(q);
    Eigen::Vector3d nu;
    nu[0] = r_obs - sp.range_bias_m - r;
    nu[1] = AngleDiff(std::atan2(z.y_m, z.x_m) - sp.bearing_bias_rad,
                      std::atan2(dy, dx) - th - camera_in_base_.heading_rad);
    nu[2] = AngleDiff(z.heading_rad, b->pose.heading_rad - th - camera_in_base_.heading_rad);
    // J_z_x: range and bearing of d = b - p_c (Thrun Eq. 7.14) through the camera offset.
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    H(0, 0) = -dx / r;
    H(0, 1) = -dy / r;
    H(0, 2) = -(dx * dpcx_dth + dy * dpcy_dth) / r;
    H(1, 0) = dy / q;
    H(1, 1) = -dx / q;
    H(1, 2) = (dy * dpcx_dth - dx * dpcy_dth) / q - 1.0;
    H(2, 2) = -1.0;
    Eigen::Vector3d R(sp.RangeVariance(r_obs), sp.BearingVariance(r_obs), sp.HeadingVariance(r_obs));
    if (sp.correlation.AsDiscount()) {  // serially correlated errors (sighting_correlation.h)
      const VarianceFactors f = sighting_memory_.Next(sp.correlation, z.id, time_s);
      R[0] *= f.range;
      R[1] *= f.bearing;
    }
    double nis = 0.0;
    const bool accepted =
        sp.correlation.AsState() || extras_.size() > 0
            ? UpdateWithErrors(H, nu, R, dim, z.id, r, &nis)
        : dim == 3               ? Correct<3>(H, nu, R, params_.gate_nis, &x_, &P_, &nis)
                                 : Correct<2>(H, nu, R, params_.gate_nis, &x_, &P_, &nis);
    if (!accepted) {
      ++rep.rejected;
      if (params_.reacquire_after > 0 && ++gated_run_ >= params_.reacquire_after) {
        // Inflate the pose's uncertainty: D P D with D = diag(sqrt(k) I_3, I), so the joint
        // covariance with the error states stays positive definite.
        P_ *= params_.reacquire_inflation;
        if (P_px_.size() > 0) P_px_ *= std::sqrt(params_.reacquire_inflation);
      }
      continue;
    }
    gated_run_ = 0;
    ++rep.used;
    rep.nis += nis;
    rep.nis_dof += dim;
  }
  return rep;
}

}  // namespace mcb
