// planar-ukf: an unscented Kalman filter for the planar robot (example plugin).
//
// E. A. Wan and R. van der Merwe, "The unscented Kalman filter for nonlinear estimation",
// IEEE AS-SPCC 2000. State x = [x_m, y_m, heading_rad] in the map frame. Sigma points and
// weights of their scaled unscented transform, with L the dimension of the transformed vector:
//   lambda = ukf_alpha^2 (L + ukf_kappa) - L,  X_0 = m,  X_i = m +- sqrt((L + lambda) P)_i,
//   Wm_0 = lambda / (L + lambda),  Wc_0 = Wm_0 + 1 - ukf_alpha^2 + ukf_beta,
//   Wm_i = Wc_i = 1 / (2 (L + lambda)).
// Angles: a mean of headings (or bearings) is the circular mean atan2(sum W sin, sum W cos),
// and every residual of an angle is wrapped into [-pi, pi).
//
// Prediction (their augmented-state UKF: the process noise is part of the state): the
// odometry increment of the step as (rot1, trans, rot2) — Thrun, Burgard and Fox, Probabilistic Robotics, 2005,
// Table 5.6 — applied in the robot frame, with independent noise on each part:
//   sd[rot1] = sqrt(a1 rot1^2 + a2 trans^2) + rot_floor,
//   sd[trans] = sqrt(a3 trans^2 + a4 (rot1^2 + rot2^2)) + trans_floor,
//   sd[rot2] = sqrt(a1 rot2^2 + a2 trans^2) + rot_floor
// (the built-in filters' form and defaults). These must not be set far above the real noise:
// the unscented transform carries a heading spread sigma into the predicted position about
// as E[cos] = exp(-sigma^2 / 2) (worse once sigma points reach past +-pi/2), so an overstated
// heading variance shrinks every predicted move (the EKF, linearised at the mean, does not)
// and the estimate falls behind between sightings.
// Odometry POSE: the increment is the odometry's own pose k-1 -> k expressed in its frame at
// k-1 (driving backwards gives a negative trans, not a half turn); VELOCITY: rot1 = rot2 =
// odom_w dt / 2 and trans = odom_v dt. The state is augmented with the 3 noises (L = 6).
//
// Update: each sighting of a mapped beacon, in turn, as range and bearing from the camera
// (camera pose in the base frame from the scenario). Noise sigmas grow with the observed range
// r as the built-in filters' do: sigma = s * max(r, sigma_min_range_m) / 1 m, s = range_sigma_m
// or bearing_sigma_rad; with beacon_map_covariance the beacon's mapped position covariance is
// added through the measurement's Jacobian in the beacon position. A sighting with NIS
// v' S^-1 v > nis_gate (default: the chi-square 99.9% point for 2 dof, as the built-in EKF) is
// rejected, as is one of an unknown beacon id or outside (0, max_range_m].
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "mcbench/estimator_plugin.hpp"
#include "small_matrix.h"

namespace {

namespace mp = mcbench::plugin;
using planar_ukf::Cholesky;
using planar_ukf::Inverse2;
using planar_ukf::Mat;

constexpr double kPi = 3.14159265358979323846;

double Wrap(double a) {  // into [-pi, pi)
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

enum ParamIndex : std::uint32_t {
  kAlpha1,
  kAlpha2,
  kAlpha3,
  kAlpha4,
  kRotFloor,
  kTransFloor,
  kRangeSigma,
  kBearingSigma,
  kSigmaMinRange,
  kMaxRange,
  kNisGate,
  kUkfAlpha,
  kUkfBeta,
  kUkfKappa,
  kBeaconCovariance,
};
// Defaults: the built-in planar EKF's (`mcbench filters`; engine planar_motion_model.h and
// beacon_sensor_model.h), since this is the same motion model (Thrun Table 5.6, variance form,
// plus a per-step standard-deviation floor) and the same range-bearing sensor model (sigmas at
// 1 m growing as max(r, 1 m)). Those were fitted on the recorded lab run, which the simulated
// lab runs are drawn from. The gate is the EKF's too: chi-square 99.9% for 2 dof.
const mcb_param_def kParams[] = {
    mp::Double("alpha1", 0.0005, 0.0, 10.0, "rad^2/rad^2", "rotation noise from rotation"),
    mp::Double("alpha2", 0.0005, 0.0, 10.0, "rad^2/m^2", "rotation noise from translation"),
    mp::Double("alpha3", 0.0005, 0.0, 10.0, "m^2/m^2", "translation noise from translation"),
    mp::Double("alpha4", 0.0001, 0.0, 10.0, "m^2/rad^2", "translation noise from rotation"),
    mp::Double("rot_floor_rad", 0.002, 0.0, 1.0, "rad", "sigma added to each rotation every step"),
    mp::Double("trans_floor_m", 0.002, 0.0, 1.0, "m", "sigma added to the translation every step"),
    mp::Double("range_sigma_m", 0.07, 1e-4, 10.0, "m", "range noise sigma at 1 m"),
    mp::Double("bearing_sigma_rad", 0.05, 1e-4, 3.0, "rad", "bearing noise sigma at 1 m"),
    mp::Double("sigma_min_range_m", 1.0, 0.0, 100.0, "m", "sigmas grow with max(range, this)"),
    mp::Double("max_range_m", 8.0, 0.1, 1000.0, "m", "reject sightings farther than this"),
    mp::Double("nis_gate", 13.8, 0.1, 1e6, "", "reject a sighting whose NIS exceeds this"),
    mp::Double("ukf_alpha", 1.0, 1e-3, 1.0, "", "sigma-point spread (Wan & van der Merwe)"),
    mp::Double("ukf_beta", 2.0, 0.0, 10.0, "", "prior knowledge of the distribution (2: Gaussian)"),
    mp::Double("ukf_kappa", 0.0, 0.0, 10.0, "", "secondary scaling"),
    mp::Bool("beacon_map_covariance", false,
             "add the beacon map's position covariance to each sighting's noise"),
};

struct Weights {
  double gamma;  // sqrt(L + lambda)
  double wm0, wc0, wi;
};
Weights MakeWeights(int L, double alpha, double beta, double kappa) {
  const double lambda = alpha * alpha * (L + kappa) - L;
  Weights w{};
  w.gamma = std::sqrt(L + lambda);
  w.wm0 = lambda / (L + lambda);
  w.wc0 = w.wm0 + 1.0 - alpha * alpha + beta;
  w.wi = 1.0 / (2.0 * (L + lambda));
  return w;
}

using State = std::array<double, 3>;
using Cov = Mat<3, 3>;

struct Beacon {
  int32_t id;
  double x_m, y_m;
  double var_x, cov_xy, var_y;
};

class PlanarUkf {
 public:
  explicit PlanarUkf(const mcb_create_args& args) {
    if (args.planar == nullptr) throw std::invalid_argument("planar-ukf: no planar scenario");
    const mp::Params p(args);
    for (std::uint32_t i = 0; i < 4; ++i) a_[i] = p.Double(kAlpha1 + i);
    rot_floor_rad_ = p.Double(kRotFloor);
    trans_floor_m_ = p.Double(kTransFloor);
    beacon_covariance_ = p.Bool(kBeaconCovariance);
    range_sigma_m_ = p.Double(kRangeSigma);
    bearing_sigma_rad_ = p.Double(kBearingSigma);
    sigma_min_range_m_ = p.Double(kSigmaMinRange);
    max_range_m_ = p.Double(kMaxRange);
    nis_gate_ = p.Double(kNisGate);
    w_state_ = MakeWeights(3, p.Double(kUkfAlpha), p.Double(kUkfBeta), p.Double(kUkfKappa));
    w_aug_ = MakeWeights(6, p.Double(kUkfAlpha), p.Double(kUkfBeta), p.Double(kUkfKappa));

    const mcb_planar_scenario& s = *args.planar;
    for (std::uint32_t i = 0; i < s.beacon_count; ++i) {
      const mcb_beacon& b = s.beacons[i];
      beacons_.push_back({b.id, b.x_m, b.y_m, b.covariance[0], b.covariance[1], b.covariance[4]});
    }
    camera_ = {s.camera_x_m, s.camera_y_m, s.camera_heading_rad};
    for (int i = 0; i < 3; ++i) {
      x_[static_cast<std::size_t>(i)] = s.init_pose[i];
      P_(i, i) = s.init_sigma[i] * s.init_sigma[i];
    }
    x_[2] = Wrap(x_[2]);
  }

  void Step(const mcb_planar_step& step, mcb_belief* belief) {
    Predict(step);
    int used = 0, rejected = 0, dof = 0;
    double nis_sum = 0.0;
    for (std::uint32_t i = 0; i < step.sighting_count; ++i) {
      double nis = 0.0;
      if (Update(step.sightings[i], &nis)) {
        ++used;
        dof += 2;
        nis_sum += nis;
      } else {
        ++rejected;
      }
    }
    for (int i = 0; i < 3; ++i) belief->mean[i] = x_[static_cast<std::size_t>(i)];
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) belief->covariance[i * 3 + j] = i <= j ? P_(i, j) : P_(j, i);
    }
    belief->measurements_used = used;
    belief->measurements_rejected = rejected;
    if (dof > 0) {
      belief->nis = nis_sum;
      belief->nis_dof = dof;
    }
    belief->particles = 0;
  }

 private:
  // The step's odometry increment (rot1, trans, rot2); false when there is none.
  bool Increment(const mcb_planar_step& step, double u[3]) {
    if (step.odometry_kind == MCB_ODOMETRY_VELOCITY) {
      if (!std::isfinite(step.odom_v_mps) || !std::isfinite(step.odom_w_radps) || step.dt_s <= 0) {
        return false;
      }
      u[0] = u[2] = 0.5 * step.odom_w_radps * step.dt_s;
      u[1] = step.odom_v_mps * step.dt_s;
      return true;
    }
    const double odom[3] = {step.odom_x_m, step.odom_y_m, step.odom_heading_rad};
    if (!std::isfinite(odom[0]) || !std::isfinite(odom[1]) || !std::isfinite(odom[2])) {
      return false;
    }
    const bool had_previous = have_odom_;
    const double prev[3] = {odom_[0], odom_[1], odom_[2]};
    for (int i = 0; i < 3; ++i) odom_[i] = odom[i];
    have_odom_ = true;
    if (!had_previous) return false;
    const double dx = odom[0] - prev[0], dy = odom[1] - prev[1];
    const double c = std::cos(prev[2]), s = std::sin(prev[2]);
    const double fwd = c * dx + s * dy, left = -s * dx + c * dy;  // in the frame at k-1
    const double dtheta = Wrap(odom[2] - prev[2]);
    double trans = std::hypot(fwd, left);
    double rot1 = trans > 1e-9 ? std::atan2(left, fwd) : 0.0;
    if (fwd < 0.0) {  // reversing: a negative translation along the heading
      trans = -trans;
      rot1 = Wrap(rot1 + kPi);
    }
    u[0] = rot1;
    u[1] = trans;
    u[2] = Wrap(dtheta - rot1);
    return true;
  }

  void Predict(const mcb_planar_step& step) {
    double u[3];
    if (!Increment(step, u)) return;
    // Augmented mean [x; 0] and covariance diag(P, M).
    Mat<6, 6> Pa{};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) Pa(i, j) = P_(i, j);
    }
    // Standard deviations of Thrun Table 5.6 lines 5-7 plus the per-step floors, exactly as the
    // built-in filters' OdometryNoiseSigmas.
    const double sd_rot1 = std::sqrt(a_[0] * u[0] * u[0] + a_[1] * u[1] * u[1]) + rot_floor_rad_;
    const double sd_trans =
        std::sqrt(a_[2] * u[1] * u[1] + a_[3] * (u[0] * u[0] + u[2] * u[2])) + trans_floor_m_;
    const double sd_rot2 = std::sqrt(a_[0] * u[2] * u[2] + a_[1] * u[1] * u[1]) + rot_floor_rad_;
    Pa(3, 3) = sd_rot1 * sd_rot1;
    Pa(4, 4) = sd_trans * sd_trans;
    Pa(5, 5) = sd_rot2 * sd_rot2;
    Mat<6, 6> La;
    if (!Cholesky(Pa, &La)) throw std::runtime_error("planar-ukf: covariance lost definiteness");

    constexpr int kPoints = 13;
    State X[kPoints];
    for (int k = 0; k < kPoints; ++k) {
      double aug[6] = {x_[0], x_[1], x_[2], 0.0, 0.0, 0.0};
      if (k > 0) {
        const int col = (k - 1) % 6;
        const double sign = k <= 6 ? 1.0 : -1.0;
        for (int i = 0; i < 6; ++i) aug[i] += sign * w_aug_.gamma * La(i, col);
      }
      const double heading1 = aug[2] + u[0] + aug[3];
      const double trans = u[1] + aug[4];
      X[k] = {aug[0] + trans * std::cos(heading1), aug[1] + trans * std::sin(heading1),
              Wrap(heading1 + u[2] + aug[5])};
    }
    MeanAndCovariance(X, kPoints, w_aug_);
  }

  // x_ and P_ from propagated sigma points (heading: circular mean, wrapped residuals).
  void MeanAndCovariance(const State* X, int n, const Weights& w) {
    State m{0.0, 0.0, 0.0};
    double hs = 0.0, hc = 0.0;
    for (int k = 0; k < n; ++k) {
      const double wm = k == 0 ? w.wm0 : w.wi;
      m[0] += wm * X[k][0];
      m[1] += wm * X[k][1];
      hs += wm * std::sin(X[k][2]);
      hc += wm * std::cos(X[k][2]);
    }
    m[2] = Wrap(std::atan2(hs, hc));
    Cov P{};
    for (int k = 0; k < n; ++k) {
      const double wc = k == 0 ? w.wc0 : w.wi;
      const double d[3] = {X[k][0] - m[0], X[k][1] - m[1], Wrap(X[k][2] - m[2])};
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) P(i, j) += wc * d[i] * d[j];
      }
    }
    x_ = m;
    P_ = Symmetric(P);
  }

  static Cov Symmetric(const Cov& P) {
    Cov S;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) S(i, j) = 0.5 * (P(i, j) + P(j, i));
    }
    return S;
  }

  const Beacon* FindBeacon(int32_t id) const {
    for (const Beacon& b : beacons_) {
      if (b.id == id) return &b;
    }
    return nullptr;
  }

  // Range and bearing of beacon b from the camera of a robot at pose s.
  std::array<double, 2> Observe(const State& s, const Beacon& b) const {
    const double c = std::cos(s[2]), sn = std::sin(s[2]);
    const double cam_x = s[0] + c * camera_[0] - sn * camera_[1];
    const double cam_y = s[1] + sn * camera_[0] + c * camera_[1];
    const double dx = b.x_m - cam_x, dy = b.y_m - cam_y;
    return {std::hypot(dx, dy), Wrap(std::atan2(dy, dx) - (s[2] + camera_[2]))};
  }

  // One sighting; false when it is rejected. *nis: its v' S^-1 v when accepted.
  bool Update(const mcb_planar_sighting& sighting, double* nis) {
    const Beacon* b = FindBeacon(sighting.beacon_id);
    const double r_obs = sighting.range_m;
    if (b == nullptr || !std::isfinite(r_obs) || !std::isfinite(sighting.bearing_rad) ||
        r_obs <= 0.0 || r_obs > max_range_m_) {
      return false;
    }
    Cov L;
    if (!Cholesky(P_, &L)) throw std::runtime_error("planar-ukf: covariance lost definiteness");
    constexpr int kPoints = 7;
    State X[kPoints];
    std::array<double, 2> Z[kPoints];
    for (int k = 0; k < kPoints; ++k) {
      X[k] = x_;
      if (k > 0) {
        const int col = (k - 1) % 3;
        const double sign = k <= 3 ? 1.0 : -1.0;
        for (int i = 0; i < 3; ++i)
          X[k][static_cast<std::size_t>(i)] += sign * w_state_.gamma * L(i, col);
        X[k][2] = Wrap(X[k][2]);
      }
      Z[k] = Observe(X[k], *b);
    }
    double z_range = 0.0, bs = 0.0, bc = 0.0;
    for (int k = 0; k < kPoints; ++k) {
      const double wm = k == 0 ? w_state_.wm0 : w_state_.wi;
      z_range += wm * Z[k][0];
      bs += wm * std::sin(Z[k][1]);
      bc += wm * std::cos(Z[k][1]);
    }
    const double z_bearing = std::atan2(bs, bc);

    // R: sensor noise (growing with range), optionally plus the beacon's mapped position
    // uncertainty J R_b J'. Off by default, as in the built-in EKF: the simulator puts every
    // beacon exactly at its mapped pose, and on a recorded run the map error is the same at
    // every sighting of a beacon (not white), so adding it to each sighting over-counts it.
    const double g = std::fmax(r_obs, sigma_min_range_m_);
    Mat<2, 2> S{};
    S(0, 0) = range_sigma_m_ * g * range_sigma_m_ * g;
    S(1, 1) = bearing_sigma_rad_ * g * bearing_sigma_rad_ * g;
    if (beacon_covariance_) {
      const double bearing_map = z_bearing + x_[2] + camera_[2];
      const double ux = std::cos(bearing_map), uy = std::sin(bearing_map);
      const double r = std::fmax(z_range, 1e-3);
      const double J[2][2] = {{ux, uy}, {-uy / r, ux / r}};  // J_z_beacon
      const double Rb[2][2] = {{b->var_x, b->cov_xy}, {b->cov_xy, b->var_y}};
      for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j) {
          for (int k = 0; k < 2; ++k) {
            for (int l = 0; l < 2; ++l) S(i, j) += J[i][k] * Rb[k][l] * J[j][l];
          }
        }
      }
    }
    Mat<3, 2> Pxz{};
    for (int k = 0; k < kPoints; ++k) {
      const double wc = k == 0 ? w_state_.wc0 : w_state_.wi;
      const double dz[2] = {Z[k][0] - z_range, Wrap(Z[k][1] - z_bearing)};
      const double dx[3] = {X[k][0] - x_[0], X[k][1] - x_[1], Wrap(X[k][2] - x_[2])};
      for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j) S(i, j) += wc * dz[i] * dz[j];
        for (int j = 0; j < 3; ++j) Pxz(j, i) += wc * dx[j] * dz[i];
      }
    }
    Mat<2, 2> S_inv;
    if (!Inverse2(S, &S_inv)) return false;
    const double v[2] = {r_obs - z_range, Wrap(sighting.bearing_rad - z_bearing)};
    const double q = v[0] * (S_inv(0, 0) * v[0] + S_inv(0, 1) * v[1]) +
                     v[1] * (S_inv(1, 0) * v[0] + S_inv(1, 1) * v[1]);
    if (!(q <= nis_gate_)) return false;

    Mat<3, 2> K{};  // Pxz S^-1
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 2; ++j) K(i, j) = Pxz(i, 0) * S_inv(0, j) + Pxz(i, 1) * S_inv(1, j);
    }
    for (int i = 0; i < 3; ++i) x_[static_cast<std::size_t>(i)] += K(i, 0) * v[0] + K(i, 1) * v[1];
    x_[2] = Wrap(x_[2]);
    Cov P = P_;  // P - K S K' = P - K Pxz'
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) P(i, j) -= K(i, 0) * Pxz(j, 0) + K(i, 1) * Pxz(j, 1);
    }
    P_ = Symmetric(P);
    *nis = q;
    return true;
  }

  double a_[4] = {0.0, 0.0, 0.0, 0.0};
  double rot_floor_rad_ = 0.0, trans_floor_m_ = 0.0;
  bool beacon_covariance_ = false;
  double range_sigma_m_ = 0.1, bearing_sigma_rad_ = 0.1, sigma_min_range_m_ = 1.0;
  double max_range_m_ = 8.0, nis_gate_ = 13.8;
  Weights w_state_{}, w_aug_{};
  std::vector<Beacon> beacons_;
  std::array<double, 3> camera_{};  // camera pose in the base frame
  State x_{};
  Cov P_{};
  double odom_[3] = {0.0, 0.0, 0.0};  // the previous odometry pose (kind POSE)
  bool have_odom_ = false;
};

}  // namespace

MCB_PLUGIN_ENTRY(host, registrar, abi, err) {
  return mp::RegisterEstimators(
      host, registrar, abi, err,
      {mp::MakeEstimatorDef<PlanarUkf>(
          "planar-ukf", "unscented Kalman filter, range-bearing sightings (example plugin)",
          kParams)});
}
