// Odometry motion model: Thrun, Burgard & Fox, Probabilistic Robotics (2005), Table 5.6
// (sample_motion_model_odometry), with a reverse-motion flip and per-step noise floors.
// Velocity motion model: ibid. Table 5.3 (sample_motion_model_velocity), the arc written as a
// chord 2 (v/w) sin(w dt / 2) along heading + w dt / 2 so that w -> 0 needs no special case.
#include "mcb/robots/planar/planar_motion_model.h"

#include <cmath>
#include <numbers>

#include "robots/planar/fast_math_inline.h"
#include "robots/planar/simd_kernels.h"
#include "mcb/core/angle.h"
#include "mcb/robots/planar/fast_math.h"

namespace mcb {

namespace {
constexpr double kPi = std::numbers::pi;

// sin(a) / a, stable near 0.
double Sinc(double a) {
  if (std::abs(a) < 1e-4) return 1.0 - a * a / 6.0;
  return std::sin(a) / a;
}

// Whether every final rotation rot2 = rot2 + sd_rot2 n3 has |rot2| <= 0.78 (< pi/4; NaN is not).
MCB_KERNEL_INLINE bool FinalRotationsAreSmall(const simd::MoveTerms& m, const double* n3,
                                              std::size_t n) {
  using fast::V4d;
  fast::V4m large{};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4)
    large |= ~(fast::Abs4(m.rot2 + m.sd_rot2 * fast::Load4(n3 + i)) <= 0.78);
  if (i < n)
    large |= ~(fast::Abs4(m.rot2 + m.sd_rot2 * fast::LoadTail4(n3 + i, n - i, 0.0)) <= 0.78);
  return !fast::Any4(large);
}

// The shared last lines of both models (Table 5.6 lines 8-10), one pass per particle:
// heading1 = h + rot1 + sd_rot1 n1, trans = trans + sd_trans n2, rot2 = rot2 + sd_rot2 n3;
// x += trans cos(heading1), y += trans sin(heading1), h = wrap(heading1 + rot2); and cos, sin of
// the new h for the sensor model and the estimate. When every |rot2| is small (the usual case:
// a step's turn), those come by angle addition from heading1's and rot2's, the latter by the
// polynomials alone (no reduction, valid for |rot2| <= pi/4); otherwise from the new h in full.
template <bool kSmallRotations>
MCB_KERNEL_INLINE void MoveColumns(const simd::MoveTerms& m, const double* __restrict n1,
                                   const double* __restrict n2, const double* __restrict n3,
                                   double* __restrict x, double* __restrict y, double* __restrict h,
                                   double* __restrict cos_h, double* __restrict sin_h,
                                   std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const double heading1 = (h[i] + m.rot1) + m.sd_rot1 * n1[i];
    const double trans = m.trans + m.sd_trans * n2[i];
    const double rot2 = m.rot2 + m.sd_rot2 * n3[i];
    double s1, c1;
    fast::SinCosOne(heading1, &s1, &c1);
    x[i] += trans * c1;
    y[i] += trans * s1;
    h[i] = fast::WrapToPi(heading1 + rot2);
    if constexpr (kSmallRotations) {
      double s2, c2;
      fast::SinCosSmall(rot2, &s2, &c2);
      cos_h[i] = c1 * c2 - s1 * s2;
      sin_h[i] = s1 * c2 + c1 * s2;
    } else {
      fast::SinCosOne(h[i], sin_h + i, cos_h + i);
    }
  }
}

MCB_KERNEL_INLINE void MoveBody(const simd::MoveTerms& m, const double* n1, const double* n2,
                                const double* n3, double* x, double* y, double* h, double* cos_h,
                                double* sin_h, std::size_t n) {
  if (FinalRotationsAreSmall(m, n3, n)) {
    MoveColumns<true>(m, n1, n2, n3, x, y, h, cos_h, sin_h, n);
  } else {
    MoveColumns<false>(m, n1, n2, n3, x, y, h, cos_h, sin_h, n);
  }
}

void MoveParticles(const simd::MoveTerms& m, const Eigen::ArrayXd& n1, const Eigen::ArrayXd& n2,
                   const Eigen::ArrayXd& n3, PlanarParticles& p, MotionScratch& s,
                   ParticleRange r) {
  const Eigen::Index b = r.begin;
  simd::Dispatch(simd::MoveParticlesBaseline, simd::MoveParticlesAvx2, simd::MoveParticlesAvx512,
                 m, n1.data() + b, n2.data() + b, n3.data() + b, p.x_m.data() + b,
                 p.y_m.data() + b, p.heading_rad.data() + b, s.c.data() + b, s.s.data() + b,
                 static_cast<std::size_t>(r.end - b));
}
}  // namespace

namespace simd {
void MoveParticlesBaseline(const MoveTerms& m, const double* n1, const double* n2, const double* n3,
                           double* x, double* y, double* h, double* cos_h, double* sin_h,
                           std::size_t n) {
  MoveBody(m, n1, n2, n3, x, y, h, cos_h, sin_h, n);
}
MCB_TARGET_AVX2 void MoveParticlesAvx2(const MoveTerms& m, const double* n1, const double* n2,
                                       const double* n3, double* x, double* y, double* h,
                                       double* cos_h, double* sin_h, std::size_t n) {
  MoveBody(m, n1, n2, n3, x, y, h, cos_h, sin_h, n);
}
MCB_TARGET_AVX512 void MoveParticlesAvx512(const MoveTerms& m, const double* n1, const double* n2,
                                           const double* n3, double* x, double* y, double* h,
                                           double* cos_h, double* sin_h, std::size_t n) {
  MoveBody(m, n1, n2, n3, x, y, h, cos_h, sin_h, n);
}
}  // namespace simd

void MotionScratch::Resize(Eigen::Index n) {
  n1.resize(n);
  n2.resize(n);
  n3.resize(n);
  heading1.resize(n);
  c.resize(n);
  s.resize(n);
}

void WrapHeadings(Eigen::ArrayXd& heading_rad) {
  for (Eigen::Index i = 0; i < heading_rad.size(); ++i)
    heading_rad[i] = fast::WrapToPi(heading_rad[i]);
}

OdometrySigmas OdometryNoiseSigmas(const OdometryIncrement& inc, const OdometryNoise& noise) {
  const double r1 = inc.rot1_rad, t = inc.trans_m, r2 = inc.rot2_rad;
  OdometrySigmas sd;
  sd.rot1_rad = std::sqrt(noise.alpha1 * r1 * r1 + noise.alpha2 * t * t) + noise.rot_floor_rad;
  sd.trans_m =
      std::sqrt(noise.alpha3 * t * t + noise.alpha4 * (r1 * r1 + r2 * r2)) + noise.trans_floor_m;
  sd.rot2_rad = std::sqrt(noise.alpha1 * r2 * r2 + noise.alpha2 * t * t) + noise.rot_floor_rad;
  return sd;
}

OdometrySigmas CorrectedOdometrySigmas(const OdometryIncrement& reading, const OdometryNoise& noise) {
  OdometrySigmas sd = OdometryNoiseSigmas(reading, noise);
  sd.rot1_rad /= 1.0 + noise.rotation_bias;
  sd.trans_m /= 1.0 + noise.translation_bias;
  sd.rot2_rad /= 1.0 + noise.rotation_bias;
  return sd;
}

bool OdometryAgreesWithCommands(const OdometryIncrement& inc, double v_cmd_mps,
                                double w_cmd_radps, double dt_s, const MotionModelParams& p) {
  const double trans_cmd = std::abs(v_cmd_mps) * dt_s;
  const double rot_odom = inc.rot1_rad + inc.rot2_rad;
  return std::abs(std::abs(inc.trans_m) - trans_cmd) <= p.gate_trans_m &&
         std::abs(WrapAngle(rot_odom - w_cmd_radps * dt_s)) <= p.gate_rot_rad;
}

void SampleOdometryMotion(const OdometryIncrement& reading, const OdometryNoise& noise,
                          PlanarParticles& p, MotionScratch& s, Rng& rng) {
  s.Resize(p.size());
  SampleOdometryMotion(reading, noise, p, s, rng, {0, p.size()});
}

void SampleOdometryMotion(const OdometryIncrement& reading, const OdometryNoise& noise,
                          PlanarParticles& p, MotionScratch& s, Rng& rng, ParticleRange r) {
  const auto n = static_cast<std::size_t>(r.end - r.begin);
  // Table 5.6 lines 5-7: noise from the reading itself, in the corrected increment's units.
  const OdometryIncrement inc = RemoveOdometryBias(reading, noise);
  const OdometrySigmas sd = CorrectedOdometrySigmas(reading, noise);
  FillStandardNormal(rng, s.n1.data() + r.begin, n);
  FillStandardNormal(rng, s.n2.data() + r.begin, n);
  FillStandardNormal(rng, s.n3.data() + r.begin, n);
  MoveParticles({inc.rot1_rad, sd.rot1_rad, inc.trans_m, sd.trans_m, inc.rot2_rad, sd.rot2_rad},
                s.n1, s.n2, s.n3, p, s, r);
}

void SampleVelocityMotion(double v, double w, double dt_s, const VelocityNoise& noise,
                          PlanarParticles& p, MotionScratch& s, Rng& rng) {
  s.Resize(p.size());
  SampleVelocityMotion(v, w, dt_s, noise, p, s, rng, {0, p.size()});
}

void SampleVelocityMotion(double v, double w, double dt_s, const VelocityNoise& noise,
                          PlanarParticles& p, MotionScratch& s, Rng& rng, ParticleRange r) {
  const auto n = static_cast<std::size_t>(r.end - r.begin);
  const double sd_v = std::sqrt(noise.alpha1 * v * v + noise.alpha2 * w * w) + noise.v_floor_mps;
  const double sd_w = std::sqrt(noise.alpha3 * v * v + noise.alpha4 * w * w) + noise.w_floor_radps;
  const double sd_g = std::sqrt(noise.alpha5 * v * v + noise.alpha6 * w * w);
  FillStandardNormal(rng, s.n1.data() + r.begin, n);
  FillStandardNormal(rng, s.n2.data() + r.begin, n);
  FillStandardNormal(rng, s.n3.data() + r.begin, n);
  for (Eigen::Index i = r.begin; i < r.end; ++i) {
    const double v_i = v + sd_v * s.n1[i];
    const double half_turn = 0.5 * (w + sd_w * s.n2[i]) * dt_s;
    s.heading1[i] = half_turn;
    s.n1[i] = v_i * dt_s * Sinc(half_turn);               // chord length
    s.n3[i] = half_turn + sd_g * s.n3[i] * dt_s;          // rest of the turn + final rotation
  }
  // Unit coefficients: heading1 = h + half_turn, trans = chord, rot2 as computed (exact).
  MoveParticles({0.0, 1.0, 0.0, 1.0, 0.0, 1.0}, s.heading1, s.n1, s.n3, p, s, r);
}

void SampleVelocityOdometryMotion(double v, double w, double dt_s,
                                  const VelocityOdometryNoise& noise, PlanarParticles& p,
                                  MotionScratch& s, Rng& rng) {
  s.Resize(p.size());
  SampleVelocityOdometryMotion(v, w, dt_s, noise, p, s, rng, {0, p.size()});
}

void SampleVelocityOdometryMotion(double v, double w, double dt_s,
                                  const VelocityOdometryNoise& noise, PlanarParticles& p,
                                  MotionScratch& s, Rng& rng, ParticleRange r) {
  const auto n = static_cast<std::size_t>(r.end - r.begin);
  const double d = noise.Displacement(v, w, dt_s), turn = noise.Turn(v, w, dt_s);
  const double sd_d = noise.DisplacementSigma(v, dt_s), sd_turn = noise.TurnSigma(w, dt_s);
  FillStandardNormal(rng, s.n1.data() + r.begin, n);  // turn
  FillStandardNormal(rng, s.n2.data() + r.begin, n);  // displacement
  // Half the (noisy) turn before the move and half after: the same normal for both halves.
  MoveParticles({0.5 * turn, 0.5 * sd_turn, d, sd_d, 0.5 * turn, 0.5 * sd_turn}, s.n1, s.n2, s.n1,
                p, s, r);
}

}  // namespace mcb
