// Rao-Blackwellised particle-filter SLAM (rbpf_slam.h; Grisetti, Stachniss and Burgard 2007).
#include "mcb/robots/planar/rbpf_slam.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "mcb/core/angle.h"
#include "mcb/core/input_error.h"
#include "mcb/robots/planar/odometry_increment.h"
#include "mcb/robots/planar/resample.h"

namespace mcb {
namespace {

constexpr double kMinMotionSigma = 1e-3;  // m and rad: keeps the motion density proper

// gmapping's MotionModel: the sigmas of the increment's x, y and heading noise.
Eigen::Vector3d MotionSigmas(const RbpfSlamParams& p, const Pose2& u) {
  const double sxy = 0.3 * p.srr;
  const double ax = std::abs(u.x_m), ay = std::abs(u.y_m), ah = std::abs(u.heading_rad);
  return {std::max(kMinMotionSigma, p.srr * ax + p.str * ah + sxy * ay),
          std::max(kMinMotionSigma, p.srr * ay + p.str * ah + sxy * ax),
          std::max(kMinMotionSigma, p.stt * ah + p.srt * std::hypot(u.x_m, u.y_m))};
}

}  // namespace

RbpfSlam::RbpfSlam(const GridGeometry& geometry, const RbpfSlamParams& params,
                   std::span<const double> beam_angles_rad, double max_range_m, const Pose2& initial,
                   const Pose2& initial_odometry, Rng rng)
    : params_(params),
      matcher_(params.match, beam_angles_rad, max_range_m),
      angles_(beam_angles_rad.begin(), beam_angles_rad.end()),
      max_range_m_(max_range_m),
      log_weight_(Eigen::ArrayXd::Zero(params.particles)),
      last_odometry_(initial_odometry),
      rng_(rng),
      last_fed_(initial_odometry) {
  MCB_ASSERT(params_.particles >= 1, "rbpf-slam needs particles");
  particles_.reserve(static_cast<std::size_t>(params_.particles));
  const TiledLogOddsMap empty(geometry, params_.mapper);
  for (int i = 0; i < params_.particles; ++i) particles_.push_back(Particle{initial, empty, nullptr});
}

void RbpfSlam::Feed(const Pose2& odometry) {
  if (params_.motion_noise != SlamMotionNoise::kCalibrated) return;
  const OdometryIncrement reading = DecomposeOdometry(last_fed_, odometry);
  const OdometryIncrement inc = RemoveOdometryBias(reading, params_.calibrated);
  last_fed_ = odometry;
  const OdometrySigmas sd = CorrectedOdometrySigmas(reading, params_.calibrated);
  const Pose2 step = RecomposeRelativeMotion(inc);
  // The step's noise in its own (x, y, heading): Jacobian of (t cos r1, t sin r1, r1 + r2).
  const double c1 = std::cos(inc.rot1_rad), s1 = std::sin(inc.rot1_rad);
  Eigen::Matrix3d js;
  js << -inc.trans_m * s1, c1, 0.0, inc.trans_m * c1, s1, 0.0, 1.0, 0.0, 1.0;
  const Eigen::Vector3d var(sd.rot1_rad * sd.rot1_rad, sd.trans_m * sd.trans_m, sd.rot2_rad * sd.rot2_rad);
  const Eigen::Matrix3d q = js * var.asDiagonal() * js.transpose();
  // u (+) step: Jacobians with respect to u and to the step (in u's frame).
  const double ch = std::cos(calibrated_u_.heading_rad), sh = std::sin(calibrated_u_.heading_rad);
  Eigen::Matrix3d ja = Eigen::Matrix3d::Identity(), jb = Eigen::Matrix3d::Identity();
  ja(0, 2) = -sh * step.x_m - ch * step.y_m;
  ja(1, 2) = ch * step.x_m - sh * step.y_m;
  jb.topLeftCorner<2, 2>() << ch, -sh, sh, ch;
  calibrated_cov_ = ja * calibrated_cov_ * ja.transpose() + jb * q * jb.transpose();
  calibrated_u_ = Compose(calibrated_u_, step);
}

Pose2 RbpfSlam::SampleMotion(const Pose2& from, const Pose2& u) {
  if (params_.motion_noise == SlamMotionNoise::kCalibrated) {
    const Eigen::Vector3d n(rng_.Normal(), rng_.Normal(), rng_.Normal());
    const Eigen::Vector3d d = calibrated_llt_ * n;
    return Compose(from, Pose2{u.x_m + d[0], u.y_m + d[1], WrapAngle(u.heading_rad + d[2])});
  }
  const Eigen::Vector3d s = MotionSigmas(params_, u);
  const double nx = rng_.Normal(), ny = rng_.Normal(), nh = rng_.Normal();
  return Compose(from, Pose2{u.x_m + s[0] * nx, u.y_m + s[1] * ny, WrapAngle(u.heading_rad + s[2] * nh)});
}

double RbpfSlam::MotionLogDensity(const Pose2& from, const Pose2& u, const Pose2& to) const {
  const Pose2 d = Between(from, to);
  if (params_.motion_noise == SlamMotionNoise::kCalibrated) {
    const Eigen::Vector3d e(d.x_m - u.x_m, d.y_m - u.y_m, AngleDiff(d.heading_rad, u.heading_rad));
    return -0.5 * e.dot(calibrated_inv_ * e) - 0.5 * calibrated_log_det_ - 1.5 * std::log(2.0 * std::numbers::pi);
  }
  const Eigen::Vector3d s = MotionSigmas(params_, u);
  const double ex = (d.x_m - u.x_m) / s[0], ey = (d.y_m - u.y_m) / s[1];
  const double eh = AngleDiff(d.heading_rad, u.heading_rad) / s[2];
  return -0.5 * (ex * ex + ey * ey + eh * eh) - std::log(s[0] * s[1] * s[2]) -
         1.5 * std::log(2.0 * std::numbers::pi);
}

bool RbpfSlam::AddScan(std::uint32_t scan, const Pose2& odometry, std::span<const double> ranges) {
  Feed(odometry);
  const Pose2 raw = Between(last_odometry_, odometry);
  if (started_ && std::hypot(raw.x_m, raw.y_m) < params_.linear_update_m &&
      std::abs(raw.heading_rad) < params_.angular_update_rad)
    return false;
  const bool calibrated = params_.motion_noise == SlamMotionNoise::kCalibrated;
  const Pose2 u = calibrated ? calibrated_u_ : raw;
  if (calibrated) {
    const Eigen::Matrix3d cov = calibrated_cov_ + kMinMotionSigma * kMinMotionSigma * Eigen::Matrix3d::Identity();
    const Eigen::LLT<Eigen::Matrix3d> llt(cov);
    calibrated_llt_ = llt.matrixL();
    calibrated_inv_ = llt.solve(Eigen::Matrix3d::Identity());
    calibrated_log_det_ = 2.0 * calibrated_llt_.diagonal().array().log().sum();
  }
  if (started_) {
    for (std::size_t i = 0; i < particles_.size(); ++i) {
      Particle& p = particles_[i];
      const Pose2 from = p.pose;
      ScanScore score;
      auto prior = [&](const Pose2& x) { return MotionLogDensity(from, u, x); };
      const Pose2 match = matcher_.HillClimb(p.map, Compose(from, u), ranges, prior, &score);
      const bool trusted = score.used > 0 && score.matched >= params_.match.min_matched_fraction * score.used;
      if (trusted) {
        const ScanProposal q = matcher_.Propose(p.map, match, ranges, prior);
        p.pose = ScanMatcher::Sample(q, rng_);
        log_weight_[static_cast<Eigen::Index>(i)] += q.log_eta;
      } else {
        const Pose2 drawn = SampleMotion(from, u);
        p.pose = drawn;
        log_weight_[static_cast<Eigen::Index>(i)] += matcher_.Score(p.map, drawn, ranges).log_likelihood;
      }
    }
    double log_normalizer = 0.0;
    const double ess = NormalizeWeights(log_weight_, &weight_, &log_normalizer);
    ess_sum_ += ess;
    if (ess < params_.resample_threshold * static_cast<double>(particles_.size())) {
      ResampleIndices(ResamplingScheme::kSystematic, weight_, static_cast<Eigen::Index>(particles_.size()),
                      rng_, &ancestors_, &cumulative_);
      std::vector<Particle> next;
      next.reserve(particles_.size());
      for (int a : ancestors_) next.push_back(particles_[static_cast<std::size_t>(a)]);  // maps shared
      particles_ = std::move(next);
      log_weight_.setZero();
      ++resamples_;
    } else {
      RenormalizeLogWeights(log_normalizer, &log_weight_);
    }
  }
  for (Particle& p : particles_) {
    p.map.Integrate(p.pose, ranges, angles_, max_range_m_);
    p.path = std::make_shared<const SlamPathNode>(SlamPathNode{scan, p.pose, p.path});
  }
  last_odometry_ = odometry;
  calibrated_u_ = Pose2{};
  calibrated_cov_.setZero();
  started_ = true;
  ++processed_;
  return true;
}

Pose2 RbpfSlam::Estimate(const Pose2& odometry) const {
  const Pose2 u = Between(last_odometry_, odometry);
  Eigen::ArrayXd w;
  NormalizeWeights(log_weight_, &w);
  double x = 0.0, y = 0.0, c = 0.0, s = 0.0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const Pose2 q = Compose(particles_[i].pose, u);
    const double wi = w[static_cast<Eigen::Index>(i)];
    x += wi * q.x_m;
    y += wi * q.y_m;
    c += wi * std::cos(q.heading_rad);
    s += wi * std::sin(q.heading_rad);
  }
  return {x, y, std::atan2(s, c)};
}

const RbpfSlam::Particle& RbpfSlam::Best() const {
  Eigen::Index best = 0;
  log_weight_.maxCoeff(&best);  // the first of equal weights
  return particles_[static_cast<std::size_t>(best)];
}

std::vector<SlamPathNode> RbpfSlam::BestPath() const {
  std::vector<SlamPathNode> path;
  for (const SlamPathNode* n = Best().path.get(); n != nullptr; n = n->parent.get())
    path.push_back({n->scan, n->pose, nullptr});
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace mcb
