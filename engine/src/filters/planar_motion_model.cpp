// Odometry motion model: Thrun, Burgard & Fox, Probabilistic Robotics (2005), Table 5.6
// (sample_motion_model_odometry), with a reverse-motion flip and per-step noise floors.
// Velocity motion model: ibid. Table 5.3 (sample_motion_model_velocity), the arc written as a
// chord 2 (v/w) sin(w dt / 2) along heading + w dt / 2 so that w -> 0 needs no special case.
#include "mcb/filters/planar_motion_model.h"

#include <cmath>
#include <numbers>

#include "mcb/core/angle.h"
#include "mcb/filters/fast_math.h"

namespace mcb {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// sin(a) / a, stable near 0.
double Sinc(double a) {
  if (std::abs(a) < 1e-4) return 1.0 - a * a / 6.0;
  return std::sin(a) / a;
}

// x += trans cos(heading1), y += trans sin(heading1), heading = heading1 + rot2: the shared
// kernel of both models, on columns prepared by the caller.
void MoveAlong(const Eigen::ArrayXd& heading1, const Eigen::ArrayXd& trans,
               const Eigen::ArrayXd& rot2, PlanarParticles& p, MotionScratch& s) {
  SinCos(heading1.data(), s.s.data(), s.c.data(), static_cast<std::size_t>(heading1.size()));
  p.x_m += trans * s.c;
  p.y_m += trans * s.s;
  p.heading_rad = heading1 + rot2;
  WrapHeadings(p.heading_rad);
}
}  // namespace

void MotionScratch::Resize(Eigen::Index n) {
  n1.resize(n);
  n2.resize(n);
  n3.resize(n);
  heading1.resize(n);
  c.resize(n);
  s.resize(n);
}

void WrapHeadings(Eigen::ArrayXd& heading_rad) {
  // a - 2 pi round(a / 2 pi), rounding by the 1.5 * 2^52 trick (vectorises without SSE4.1).
  constexpr double kRoundMagic = 6755399441055744.0;
  heading_rad -= kTwoPi * ((heading_rad * (1.0 / kTwoPi) + kRoundMagic) - kRoundMagic);
  // That gives [-pi, pi]; fold pi (and any rounding spill) back into [-pi, pi).
  heading_rad = (heading_rad >= kPi).select(heading_rad - kTwoPi, heading_rad);
  heading_rad = (heading_rad < -kPi).select(heading_rad + kTwoPi, heading_rad);
}

OdometryIncrement DecomposeOdometry(const Pose2& from, const Pose2& to) {
  OdometryIncrement inc;
  const double dx = to.x_m - from.x_m, dy = to.y_m - from.y_m;
  const double trans = std::hypot(dx, dy);
  const double dtheta = AngleDiff(to.heading_rad, from.heading_rad);
  if (trans < 1e-9) {
    inc.rot2_rad = dtheta;
    return inc;
  }
  double rot1 = AngleDiff(std::atan2(dy, dx), from.heading_rad);
  double signed_trans = trans;
  if (std::abs(rot1) > kPi / 2) {  // reverse motion
    rot1 = WrapAngle(rot1 - kPi);
    signed_trans = -trans;
  }
  inc.rot1_rad = rot1;
  inc.trans_m = signed_trans;
  inc.rot2_rad = AngleDiff(dtheta, rot1);
  return inc;
}

Pose2 ApplyIncrement(const Pose2& pose, const OdometryIncrement& inc) {
  const double h1 = pose.heading_rad + inc.rot1_rad;
  return {pose.x_m + inc.trans_m * std::cos(h1), pose.y_m + inc.trans_m * std::sin(h1),
          WrapAngle(h1 + inc.rot2_rad)};
}

bool OdometryAgreesWithCommands(const OdometryIncrement& inc, double v_cmd_mps,
                                double w_cmd_radps, double dt_s, const MotionModelParams& p) {
  const double trans_cmd = std::abs(v_cmd_mps) * dt_s;
  const double rot_odom = inc.rot1_rad + inc.rot2_rad;
  return std::abs(std::abs(inc.trans_m) - trans_cmd) <= p.gate_trans_m &&
         std::abs(WrapAngle(rot_odom - w_cmd_radps * dt_s)) <= p.gate_rot_rad;
}

void SampleOdometryMotion(const OdometryIncrement& inc, const OdometryNoise& noise,
                          PlanarParticles& p, MotionScratch& s, Rng& rng) {
  const Eigen::Index n = p.size();
  s.Resize(n);
  const double r1 = inc.rot1_rad, t = inc.trans_m, r2 = inc.rot2_rad;
  // Table 5.6 lines 5-7: noise variances from the increment itself.
  const double sd_r1 = std::sqrt(noise.alpha1 * r1 * r1 + noise.alpha2 * t * t) + noise.rot_floor_rad;
  const double sd_t =
      std::sqrt(noise.alpha3 * t * t + noise.alpha4 * (r1 * r1 + r2 * r2)) + noise.trans_floor_m;
  const double sd_r2 = std::sqrt(noise.alpha1 * r2 * r2 + noise.alpha2 * t * t) + noise.rot_floor_rad;
  FillStandardNormal(rng, s.n1.data(), static_cast<std::size_t>(n));
  FillStandardNormal(rng, s.n2.data(), static_cast<std::size_t>(n));
  FillStandardNormal(rng, s.n3.data(), static_cast<std::size_t>(n));
  s.heading1 = p.heading_rad + r1 + sd_r1 * s.n1;
  s.n2 = t + sd_t * s.n2;    // noisy translation
  s.n3 = r2 + sd_r2 * s.n3;  // noisy final rotation
  MoveAlong(s.heading1, s.n2, s.n3, p, s);
}

void SampleVelocityMotion(double v, double w, double dt_s, const VelocityNoise& noise,
                          PlanarParticles& p, MotionScratch& s, Rng& rng) {
  const Eigen::Index n = p.size();
  s.Resize(n);
  const double sd_v = std::sqrt(noise.alpha1 * v * v + noise.alpha2 * w * w) + noise.v_floor_mps;
  const double sd_w = std::sqrt(noise.alpha3 * v * v + noise.alpha4 * w * w) + noise.w_floor_radps;
  const double sd_g = std::sqrt(noise.alpha5 * v * v + noise.alpha6 * w * w);
  FillStandardNormal(rng, s.n1.data(), static_cast<std::size_t>(n));
  FillStandardNormal(rng, s.n2.data(), static_cast<std::size_t>(n));
  FillStandardNormal(rng, s.n3.data(), static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const double v_i = v + sd_v * s.n1[i];
    const double half_turn = 0.5 * (w + sd_w * s.n2[i]) * dt_s;
    s.heading1[i] = p.heading_rad[i] + half_turn;
    s.n1[i] = v_i * dt_s * Sinc(half_turn);               // chord length
    s.n3[i] = half_turn + sd_g * s.n3[i] * dt_s;          // rest of the turn + final rotation
  }
  MoveAlong(s.heading1, s.n1, s.n3, p, s);
}

}  // namespace mcb
