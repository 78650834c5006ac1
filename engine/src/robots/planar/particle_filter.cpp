// Monte Carlo localisation: Thrun, Burgard & Fox, Probabilistic Robotics (2005), Table 8.2 (MCL)
// and Table 8.3 (augmented MCL); resampling only when the effective sample size is low (Liu &
// Chen 1995; Doucet, Godsill & Andrieu 2000); KLD-sampling after Fox (2003), Table 1.
#include "mcb/robots/planar/particle_filter.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "robots/planar/fast_math_inline.h"
#include "robots/planar/particle_blocks.h"
#include "robots/planar/simd_kernels.h"
#include "mcb/core/angle.h"
#include "mcb/robots/planar/fast_math.h"
#include "mcb/robots/planar/occupancy_grid.h"
#include "mcb/robots/planar/tempering.h"

namespace mcb {

namespace {
constexpr double kPi = std::numbers::pi;

// The weighted sums of x, y, cos h and sin h (NormalizeFilterWeights gives the same in its last
// pass): sums per lane (fast::V4d), a column's tail padded with zero weight.
MCB_KERNEL_INLINE void MeanSums(const double* __restrict w, const double* __restrict x,
                                const double* __restrict y, const double* __restrict cos_h,
                                const double* __restrict sin_h, std::size_t n, double sums[4]) {
  using fast::V4d;
  V4d sx{}, sy{}, sc{}, ss{};
  auto add_means = [&](const V4d& wv, const V4d& xv, const V4d& yv, const V4d& cv, const V4d& sv) {
    sx += wv * xv;
    sy += wv * yv;
    sc += wv * cv;
    ss += wv * sv;
  };
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4)
    add_means(fast::Load4(w + i), fast::Load4(x + i), fast::Load4(y + i), fast::Load4(cos_h + i),
              fast::Load4(sin_h + i));
  if (i < n) {
    const std::size_t r = n - i;
    add_means(fast::LoadTail4(w + i, r, 0.0), fast::LoadTail4(x + i, r, 0.0),
              fast::LoadTail4(y + i, r, 0.0), fast::LoadTail4(cos_h + i, r, 0.0),
              fast::LoadTail4(sin_h + i, r, 0.0));
  }
  sums[0] = fast::Total(sx);
  sums[1] = fast::Total(sy);
  sums[2] = fast::Total(sc);
  sums[3] = fast::Total(ss);
}

// Weighted mean (circular for the heading), then the covariance about it: two passes (one when
// the mean's sums are given), sums per lane (fast::V4d), a column's tail padded with zero weight.
MCB_KERNEL_INLINE void PoseMomentsColumns(const double* __restrict w, const double* __restrict x,
                                          const double* __restrict y, const double* __restrict h,
                                          const double* __restrict cos_h,
                                          const double* __restrict sin_h, std::size_t n,
                                          const double* given_sums, double out[9]) {
  using fast::V4d;
  double sums[4];
  if (given_sums != nullptr) {
    for (int k = 0; k < 4; ++k) sums[k] = given_sums[k];
  } else {
    MeanSums(w, x, y, cos_h, sin_h, n, sums);
  }
  const double mx = sums[0], my = sums[1];
  const double mh = std::atan2(sums[3], sums[2]);
  std::size_t i = 0;
  V4d xx{}, yy{}, hh{}, xy{}, xh{}, yh{};
  auto add_covariance = [&](const V4d& wv, const V4d& xv, const V4d& yv, const V4d& hv) {
    const V4d dx = xv - mx, dy = yv - my, dh = fast::WrapToPi<V4d>(hv - mh);
    const V4d wdx = wv * dx, wdy = wv * dy, wdh = wv * dh;
    xx += wdx * dx;
    yy += wdy * dy;
    hh += wdh * dh;
    xy += wdx * dy;
    xh += wdx * dh;
    yh += wdy * dh;
  };
  for (i = 0; i + 4 <= n; i += 4)
    add_covariance(fast::Load4(w + i), fast::Load4(x + i), fast::Load4(y + i), fast::Load4(h + i));
  if (i < n) {  // padding at the mean: zero deviation, zero weight
    const std::size_t r = n - i;
    add_covariance(fast::LoadTail4(w + i, r, 0.0), fast::LoadTail4(x + i, r, mx),
                   fast::LoadTail4(y + i, r, my), fast::LoadTail4(h + i, r, mh));
  }
  const double m[9] = {mx,
                       my,
                       mh,
                       fast::Total(xx),
                       fast::Total(yy),
                       fast::Total(hh),
                       fast::Total(xy),
                       fast::Total(xh),
                       fast::Total(yh)};
  for (int k = 0; k < 9; ++k) out[k] = m[k];
}

}  // namespace

namespace simd {
void PoseMomentsBaseline(const double* w, const double* x, const double* y, const double* h,
                         const double* cos_h, const double* sin_h, std::size_t n,
                         const double* mean_sums, double out[9]) {
  PoseMomentsColumns(w, x, y, h, cos_h, sin_h, n, mean_sums, out);
}
MCB_TARGET_AVX2 void PoseMomentsAvx2(const double* w, const double* x, const double* y,
                                     const double* h, const double* cos_h, const double* sin_h,
                                     std::size_t n, const double* mean_sums, double out[9]) {
  PoseMomentsColumns(w, x, y, h, cos_h, sin_h, n, mean_sums, out);
}
MCB_TARGET_AVX512 void PoseMomentsAvx512(const double* w, const double* x, const double* y,
                                         const double* h, const double* cos_h,
                                         const double* sin_h, std::size_t n,
                                         const double* mean_sums, double out[9]) {
  PoseMomentsColumns(w, x, y, h, cos_h, sin_h, n, mean_sums, out);
}
}  // namespace simd

Pose2 FreeSpace::Sample(Rng& rng) const {
  Pose2 p;
  if (grid != nullptr) {
    const auto [x, y] = grid->SampleFree(rng);
    p.x_m = x;
    p.y_m = y;
  } else {
    p.x_m = rng.Uniform(x_lo, x_hi);
    p.y_m = rng.Uniform(y_lo, y_hi);
  }
  p.heading_rad = rng.Uniform(-kPi, kPi);
  return p;
}

FreeSpace MakeFreeSpace(const OccupancyGrid* grid, const BeaconMap& map, double margin_m) {
  FreeSpace f;
  f.grid = grid;
  if (map.beacons.empty()) return f;
  f.x_lo = f.x_hi = map.beacons.front().pose.x_m;
  f.y_lo = f.y_hi = map.beacons.front().pose.y_m;
  for (const Beacon& b : map.beacons) {
    f.x_lo = std::min(f.x_lo, b.pose.x_m);
    f.x_hi = std::max(f.x_hi, b.pose.x_m);
    f.y_lo = std::min(f.y_lo, b.pose.y_m);
    f.y_hi = std::max(f.y_hi, b.pose.y_m);
  }
  f.x_lo -= margin_m;
  f.x_hi += margin_m;
  f.y_lo -= margin_m;
  f.y_hi += margin_m;
  return f;
}

PlanarParticleFilter::PlanarParticleFilter(const ParticleFilterParams& params,
                                           const BeaconMap& map, const Pose2& camera_in_base,
                                           const FreeSpace& free_space,
                                           const LikelihoodField* laser_field)
    : params_(params),
      map_(map),
      laser_field_(laser_field),
      camera_in_base_(camera_in_base),
      free_space_(free_space) {
  MCB_ASSERT(params_.particles >= 1, "a particle filter needs at least one particle");
  MCB_ASSERT(params_.sensors == PlanarSensors::kBeacons || laser_field_ != nullptr,
             "a particle filter weighing laser scans needs the likelihood field");
  particles_.Resize(params_.particles);
  gathered_.Resize(params_.particles);
  camera_state_.Reset(params_.camera);
  ResetWeights();
  if (params_.adaptive.enabled) bins_.Reserve(params_.particles);
  if (params_.variance_lag > 0) lineage_.Configure(params_.variance_lag, params_.particles);
  if (params_.tempering) {  // sized now, so that a step allocates nothing (header)
    temper_base_.resize(params_.particles);
    temper_lw_.resize(params_.particles);
    temper_w_.resize(params_.particles);
  }
}

void PlanarParticleFilter::ResetWeights() {
  const Eigen::Index n = particles_.size();
  particles_.log_weight.setZero(n);
  weight_.setConstant(n, 1.0 / static_cast<double>(n));
  ess_ = static_cast<double>(n);
  mean_sums_valid_ = false;
}

void PlanarParticleFilter::InitAroundPose(const Pose2& pose, Rng& rng) {
  const auto& sg = params_.init.sigma;
  for (Eigen::Index i = 0; i < particles_.size(); ++i) {
    particles_.x_m[i] = pose.x_m + sg[0] * rng.Normal();
    particles_.y_m[i] = pose.y_m + sg[1] * rng.Normal();
    particles_.heading_rad[i] = WrapAngle(pose.heading_rad + sg[2] * rng.Normal());
  }
  ResetWeights();
  trig_valid_ = false;
  spread_anchor_ = pose;
  if (params_.variance_lag > 0) lineage_.Reset(particles_.size());
}

void PlanarParticleFilter::InitGlobal(Rng& rng) {
  for (Eigen::Index i = 0; i < particles_.size(); ++i) {
    const Pose2 p = free_space_.Sample(rng);
    particles_.x_m[i] = p.x_m;
    particles_.y_m[i] = p.y_m;
    particles_.heading_rad[i] = p.heading_rad;
  }
  ResetWeights();
  trig_valid_ = false;
  if (params_.variance_lag > 0) lineage_.Reset(particles_.size());
  spread_anchor_ = Moments().mean;
}

bool PlanarParticleFilter::Predict(const PlanarStep& prev, const PlanarStep& cur, Rng& rng) {
  const MotionModelParams& m = params_.motion;
  const OdometryIncrement reading = DecomposeOdometry(prev.odom, cur.odom);
  const OdometryIncrement inc = RemoveOdometryBias(reading, m.odometry);
  const double dt_s = std::max(0.0, cur.time_s - prev.time_s);
  const bool velocity_odometry = std::isfinite(prev.odom_v_mps);
  bool use_odometry = m.type == MotionModelType::kOdometry || velocity_odometry;
  if (m.type == MotionModelType::kCombined && !velocity_odometry)
    use_odometry = OdometryAgreesWithCommands(inc, prev.v_cmd_mps, prev.w_cmd_radps, dt_s, m);
  auto move = [&](Rng& r, ParticleRange block) {
    if (velocity_odometry) {
      SampleVelocityOdometryMotion(prev.odom_v_mps, prev.odom_w_radps, dt_s, m.rate, particles_,
                                   motion_scratch_, r, block);
    } else if (use_odometry) {
      SampleOdometryMotion(reading, m.odometry, particles_, motion_scratch_, r, block);
    } else {
      SampleVelocityMotion(prev.v_cmd_mps, prev.w_cmd_radps, dt_s, m.velocity, particles_,
                           motion_scratch_, r, block);
    }
  };
  const Eigen::Index n = particles_.size();
  motion_scratch_.Resize(n);
  // Large N: each block, while its moved columns are in cache, also sums what the estimate's
  // mean needs (Moments' blocked MeanSums, the same per-block sums combined in the same order, so
  // the same bits), sparing Moments a pass over the set when no update changes the weights.
  constexpr Eigen::Index kMaxMeanBlocks = 256;  // Moments' limit for its blocked form
  const bool mean_in_blocks = UsesParticleBlocks(n) && ParticleBlockCount(n) <= kMaxMeanBlocks &&
                              weight_.size() == n;
  double part[kMaxMeanBlocks][4];
  if (UsesParticleBlocks(n)) {  // in parallel, each block with its own stream
    const std::uint64_t key = rng.NextU64();
    ForEachParticleBlock(n, [&](Eigen::Index b, Eigen::Index begin, Eigen::Index end) {
      Rng block_rng = BlockStream(key, b);
      move(block_rng, {begin, end});
      if (mean_in_blocks)
        MeanSums(weight_.data() + begin, particles_.x_m.data() + begin,
                 particles_.y_m.data() + begin, motion_scratch_.c.data() + begin,
                 motion_scratch_.s.data() + begin, static_cast<std::size_t>(end - begin), part[b]);
    });
  } else {
    move(rng, {0, n});
  }
  // The move left cos and sin of the new headings in the scratch (planar_motion_model.h).
  heading_cos_.swap(motion_scratch_.c);
  heading_sin_.swap(motion_scratch_.s);
  trig_valid_ = true;
  mean_sums_valid_ = mean_in_blocks;
  if (mean_in_blocks) {
    for (int k = 0; k < 4; ++k) {
      mean_sums_[k] = 0.0;
      for (Eigen::Index b = 0; b < ParticleBlockCount(n); ++b) mean_sums_[k] += part[b][k];
    }
  }
  return use_odometry;
}

void PlanarParticleFilter::EnsureTrig() {
  if (trig_valid_) return;
  const Eigen::Index n = particles_.size();
  heading_cos_.resize(n);
  heading_sin_.resize(n);
  SinCos(particles_.heading_rad.data(), heading_sin_.data(), heading_cos_.data(),
         static_cast<std::size_t>(n));
  trig_valid_ = true;
}

UpdateReport PlanarParticleFilter::Update(const BeaconSighting* sightings, int count, Rng& rng,
                                          double time_s, const LaserScanView* scan) {
  UpdateReport report;
  const Eigen::Index n = particles_.size();
  const RecoveryParams& rec = params_.recovery;
  if (params_.sensors == PlanarSensors::kLaser) count = 0;
  const bool laser = params_.sensors != PlanarSensors::kBeacons && scan != nullptr;
  double inject_p = 0.0;
  const VarianceFactors* factors = nullptr;
  int measured = 0;  // sightings and beams weighed
  if (count > 0 || laser) {
    EnsureTrig();
    if (count > 0 && params_.sensor.correlation.AsDiscount()) {
      factors_.assign(static_cast<std::size_t>(count), VarianceFactors{});
      for (int k = 0; k < count; ++k)
        if (UsableBeacon(params_.sensor, map_, sightings[k]) != nullptr)
          factors_[static_cast<std::size_t>(k)] =
              sighting_memory_.Next(params_.sensor.correlation, sightings[k].id, time_s);
      factors = factors_.data();
    }
    if (count > 0 && params_.camera_range_state && params_.camera.Enabled()) {
      if (factors == nullptr) {
        factors_.assign(static_cast<std::size_t>(count), VarianceFactors{});
        factors = factors_.data();
      }
      corrected_.assign(sightings, sightings + count);
      camera_state_.CorrectAndUpdate(params_.sensor, map_, camera_in_base_, time_s, particles_,
                                     weight_, heading_cos_, heading_sin_, corrected_.data(),
                                     count, factors_.data());
      sightings = corrected_.data();
    }
    auto weigh = [&]() {
      int m = 0;
      if (count > 0) {
        report.sightings = Weigh(sightings, count, time_s, factors);
        m = report.sightings.weighed;
      }
      if (laser) {
        report.beams = laser_field_->WeighScan(*scan, heading_cos_, heading_sin_, particles_,
                                               sensor_scratch_.step_loglik, m == 0,
                                               laser_scratch_);
        m += report.beams;
      }
      return m;
    };
    measured = weigh();
    if (measured > 0) {
      const double inv = 1.0 / static_cast<double>(measured);
      if (rec.type == RecoveryType::kSpread &&
          sensor_scratch_.step_loglik.maxCoeff() * inv < rec.collapse_loglik) {
        // Every particle is far from what the sensors see: scatter them around the last
        // estimate and weigh the scattered set on this step's measurements.
        Spread(spread_anchor_, rng);
        EnsureTrig();
        measured = weigh();
        report.recovered = true;
      } else if (rec.type == RecoveryType::kAugmented) {
        double w_avg = 0.0;
        constexpr Eigen::Index kMaxBlocks = 256;  // on the stack; more blocks: one pass
        // exp(l / measured) summed by the vectorised kernel (log-likelihoods <= 0: the beacon
        // model's always), else by libm's exp.
        const double* loglik = sensor_scratch_.step_loglik.data();
        auto block_sum = [&](Eigen::Index begin, Eigen::Index end) {
          double sum = 0.0;
          if (!simd::Dispatch(simd::SumExpScaledBaseline, simd::SumExpScaledAvx2,
                              simd::SumExpScaledAvx512, loglik + begin, inv,
                              static_cast<std::size_t>(end - begin), &sum))
            sum = (sensor_scratch_.step_loglik.segment(begin, end - begin) * inv).exp().sum();
          return sum;
        };
        if (UsesParticleBlocks(n) && ParticleBlockCount(n) <= kMaxBlocks) {
          // In blocks, in parallel, the blocks' sums added in block order.
          double part[kMaxBlocks];
          ForEachParticleBlock(n, [&](Eigen::Index b, Eigen::Index begin, Eigen::Index end) {
            part[b] = block_sum(begin, end);
          });
          for (Eigen::Index b = 0; b < ParticleBlockCount(n); ++b) w_avg += part[b];
        } else {
          w_avg = block_sum(0, n);
        }
        w_avg /= static_cast<double>(n);
        inject_p = averages_.Update(w_avg, rec.alpha_slow, rec.alpha_fast, rec.max_injection);
      }
    }
  }
  if (measured == 0 && !report.recovered) {
    // Nothing weighed: the weights (normalised at the last update) are unchanged.
    report.ess = ess_;
    UpdateSpreadAnchor();
    return report;
  }
  // The weights, the log-weights renormalised (kept when there is no resampling, so that they
  // stay bounded) and the estimate's weighted sums, in three passes.
  EnsureTrig();
  weight_.resize(n);
  double log_normalizer = 0.0;
  report.ess = NormalizeFilterWeights(particles_.log_weight.data(), weight_.data(),
      particles_.x_m.data(), particles_.y_m.data(), heading_cos_.data(), heading_sin_.data(),
      static_cast<std::size_t>(n), &log_normalizer, mean_sums_);
  mean_sums_valid_ = !std::isnan(log_normalizer);
  // (Not with the sighting errors as state: a stage would update the error means again; nor
  // with the laser: a stage re-weighs the sightings only.)
  if (params_.tempering && params_.regularization > 0.0 && report.sightings.weighed > 0 &&
      !params_.sensor.correlation.AsState() && !laser &&
      report.ess < params_.resample_threshold * static_cast<double>(n)) {
    report.stages = Temper(sightings, count, factors, rng);
    report.resampled = report.stages > 1;
    weight_.resize(particles_.size());
    report.ess = NormalizeFilterWeights(particles_.log_weight.data(), weight_.data(),
        particles_.x_m.data(), particles_.y_m.data(), heading_cos_.data(), heading_sin_.data(),
        static_cast<std::size_t>(particles_.size()), &log_normalizer, mean_sums_);
    mean_sums_valid_ = !std::isnan(log_normalizer);
  }
  ess_ = report.ess;
  const Eigen::Index m = particles_.size();  // n, or what KLD-sampling in Temper left
  const bool inject = inject_p * static_cast<double>(m) >= 1.0;
  if (report.ess < params_.resample_threshold * static_cast<double>(m) || inject) {
    const bool regularize = params_.regularization > 0.0;
    Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
    if (regularize) spread = Moments().spread;  // of the weighted set, before resampling
    if (params_.adaptive.enabled) {
      ResampleKld(rng);
    } else {
      Resample(m, rng);
    }
    if (regularize) Regularize(spread, rng);
    report.resampled = true;
    if (inject) {
      Inject(inject_p, sightings, count, rng);
      report.recovered = true;
    }
  }
  UpdateSpreadAnchor();
  return report;
}

int PlanarParticleFilter::Temper(const BeaconSighting* sightings, int count,
                                 const VarianceFactors* factors, Rng& rng) {
  // The log-weights are (renormalised) base + L, L this step's log-likelihood in the scratch.
  temper_base_ = particles_.log_weight - sensor_scratch_.step_loglik;
  double remaining = 1.0;
  int stage = 1;
  for (;; ++stage) {
    const double target = params_.resample_threshold * static_cast<double>(particles_.size());
    const double phi = stage == kMaxTemperingStages
                           ? remaining
                           : TemperingExponent(temper_base_, sensor_scratch_.step_loglik,
                                               remaining, target, &temper_lw_, &temper_w_);
    particles_.log_weight = temper_base_ + phi * sensor_scratch_.step_loglik;
    if (phi >= remaining) break;
    remaining -= phi;
    // Resample the stage's weighted set, regularise it (as after any resampling) and weigh the
    // moved particles on the same sightings.
    NormalizeWeights(particles_.log_weight, &weight_);
    mean_sums_valid_ = false;
    const Eigen::Matrix3d spread = Moments().spread;
    if (params_.adaptive.enabled) {
      ResampleKld(rng);  // the stages' resamplings are the step's: KLD-sampling sizes them
    } else {
      Resample(particles_.size(), rng);
    }
    Regularize(spread, rng);
    EnsureTrig();
    WeighSightings(params_.sensor, map_, camera_in_base_, sightings, count, heading_cos_,
                   heading_sin_, particles_, sensor_scratch_, factors);
    temper_base_.setZero(particles_.size());
  }
  mean_sums_valid_ = false;
  return stage;
}

SightingCounts PlanarParticleFilter::Weigh(const BeaconSighting* sightings, int count,
                                           double time_s, const VarianceFactors* factors) {
  if (params_.sensor.correlation.AsState())  // the correlated errors as state
    return error_state_.Weigh(params_.sensor, map_, camera_in_base_, sightings, count, time_s,
                              heading_cos_, heading_sin_, particles_, sensor_scratch_);
  return WeighSightings(params_.sensor, map_, camera_in_base_, sightings, count, heading_cos_,
                        heading_sin_, particles_, sensor_scratch_, factors);
}

void PlanarParticleFilter::Regularize(const Eigen::Matrix3d& covariance, Rng& rng) {
  // Post-resampling regularisation (Musso, Oudjane and Le Gland, "Improving regularised
  // particle filters", in Doucet et al., Sequential Monte Carlo Methods in Practice, 2001,
  // ch. 12): each resampled particle moves by h L e, e ~ N(0, I_3), L L' the weighted
  // covariance before resampling and h = regularization * (4 / (N (d + 2)))^(1 / (d + 4)), the
  // Gaussian kernel's optimal bandwidth for d = 3. It restores the spread that resampling
  // duplicates lose, so the set's covariance does not shrink below the posterior's.
  const Eigen::Index n = particles_.size();
  const Eigen::LLT<Eigen::Matrix3d> llt(covariance);
  if (llt.info() != Eigen::Success || n < 2) return;
  const Eigen::Matrix3d L = llt.matrixL();
  const double h = params_.regularization * std::pow(4.0 / (static_cast<double>(n) * 5.0), 1.0 / 7.0);
  // e's three components as three columns of the ziggurat's normals (FillStandardNormal, the
  // move's generator: vectorised, no libm), in the move's scratch (free between moves).
  const double l00 = L(0, 0), l10 = L(1, 0), l11 = L(1, 1), l20 = L(2, 0), l21 = L(2, 1),
               l22 = L(2, 2);
  MotionScratch& e = motion_scratch_;
  e.n1.resize(n);
  e.n2.resize(n);
  e.n3.resize(n);
  auto jitter = [&](Rng& r, Eigen::Index begin, Eigen::Index end) {
    const auto m = static_cast<std::size_t>(end - begin);
    FillStandardNormal(r, e.n1.data() + begin, m);
    FillStandardNormal(r, e.n2.data() + begin, m);
    FillStandardNormal(r, e.n3.data() + begin, m);
    double* __restrict x = particles_.x_m.data();
    double* __restrict y = particles_.y_m.data();
    const double* __restrict e1 = e.n1.data();
    const double* __restrict e2 = e.n2.data();
    const double* __restrict e3 = e.n3.data();
    for (Eigen::Index k = begin; k < end; ++k) {
      x[k] += h * (l00 * e1[k]);
      y[k] += h * (l10 * e1[k] + l11 * e2[k]);
    }
    double* h_rad = particles_.heading_rad.data();
    for (Eigen::Index k = begin; k < end; ++k)
      h_rad[k] = WrapAngle(h_rad[k] + h * (l20 * e1[k] + l21 * e2[k] + l22 * e3[k]));
  };
  if (UsesParticleBlocks(n)) {  // in parallel, each block with its own stream
    const std::uint64_t key = rng.NextU64();
    ForEachParticleBlock(n, [&](Eigen::Index b, Eigen::Index begin, Eigen::Index end) {
      Rng block_rng = BlockStream(key, b);
      jitter(block_rng, begin, end);
    });
  } else {
    jitter(rng, 0, n);
  }
  trig_valid_ = false;
  mean_sums_valid_ = false;
}

void PlanarParticleFilter::UpdateSpreadAnchor() {
  // Only spread recovery reads the anchor: other configurations skip the moments.
  if (params_.recovery.type == RecoveryType::kSpread) spread_anchor_ = Moments().mean;
}

void PlanarParticleFilter::Resample(Eigen::Index n_out, Rng& rng) {
  ResampleIndices(params_.resampling, weight_, n_out, rng, &ancestors_, &cumulative_);
  gathered_.Resize(n_out);
  const bool trig = trig_valid_ && n_out == particles_.size();
  if (trig) motion_scratch_.Resize(n_out);
  // Reuse cos/sin of the surviving headings (the gather of both columns is cheaper).
  auto gather = [&](Eigen::Index begin, Eigen::Index end) {
    for (Eigen::Index k = begin; k < end; ++k) {
      const int a = ancestors_[static_cast<std::size_t>(k)];
      gathered_.x_m[k] = particles_.x_m[a];
      gathered_.y_m[k] = particles_.y_m[a];
      gathered_.heading_rad[k] = particles_.heading_rad[a];
    }
    if (trig) {
      for (Eigen::Index k = begin; k < end; ++k) {
        const int a = ancestors_[static_cast<std::size_t>(k)];
        motion_scratch_.c[k] = heading_cos_[a];
        motion_scratch_.s[k] = heading_sin_[a];
      }
    }
  };
  if (UsesParticleBlocks(n_out)) {  // elementwise: the same in blocks, in parallel
    ForEachParticleBlock(n_out, [&](Eigen::Index, Eigen::Index begin, Eigen::Index end) {
      gather(begin, end);
    });
  } else {
    gather(0, n_out);
  }
  if (trig) {
    heading_cos_.swap(motion_scratch_.c);
    heading_sin_.swap(motion_scratch_.s);
  }
  std::swap(particles_, gathered_);
  if (params_.sensor.correlation.AsState()) error_state_.Gather(ancestors_);
  trig_valid_ = trig;
  ResetWeights();
  if (params_.variance_lag > 0) lineage_.Resampled(ancestors_);
}

void PlanarParticleFilter::ResampleKld(Rng& rng) {
  // Fox 2003, Table 1: draw from the weighted set until n exceeds the bound for the occupied
  // bins (and the minimum), at most params_.particles.
  const KldParams& k = params_.adaptive;
  const int n_max = params_.particles;
  CumulativeWeights(weight_, &cumulative_);
  bins_.Clear();
  ancestors_.clear();
  ancestors_.reserve(static_cast<std::size_t>(n_max));
  int n = 0;
  double bound = 1.0;
  while (n < n_max && (n < k.min_particles || static_cast<double>(n) < bound)) {
    const int a = DrawFromCumulative(cumulative_, rng);
    ancestors_.push_back(a);
    ++n;
    if (bins_.Insert(particles_.x_m[a], particles_.y_m[a], particles_.heading_rad[a], k.bin_xy_m,
                     k.bin_heading_rad))
      bound = KldSampleBound(bins_.occupied(), k.epsilon, k.z_quantile);
  }
  gathered_.Resize(n);
  for (int i = 0; i < n; ++i) {
    const int a = ancestors_[static_cast<std::size_t>(i)];
    gathered_.x_m[i] = particles_.x_m[a];
    gathered_.y_m[i] = particles_.y_m[a];
    gathered_.heading_rad[i] = particles_.heading_rad[a];
  }
  std::swap(particles_, gathered_);
  if (params_.sensor.correlation.AsState()) error_state_.Gather(ancestors_);
  trig_valid_ = false;
  ResetWeights();
  if (params_.variance_lag > 0) lineage_.Resampled(ancestors_);
}

void PlanarParticleFilter::Spread(const Pose2& around, Rng& rng) {
  const RecoveryParams& rec = params_.recovery;
  for (Eigen::Index i = 0; i < particles_.size(); ++i) {
    // Uniform in the disc: radius sqrt(u) R.
    const double r = rec.spread_radius_m * std::sqrt(rng.Uniform());
    const double a = rng.Uniform(-kPi, kPi);
    particles_.x_m[i] = around.x_m + r * std::cos(a);
    particles_.y_m[i] = around.y_m + r * std::sin(a);
    particles_.heading_rad[i] =
        WrapAngle(around.heading_rad + rng.Uniform(-rec.spread_heading_rad, rec.spread_heading_rad));
  }
  ResetWeights();
  trig_valid_ = false;
  if (params_.variance_lag > 0) lineage_.Reset(particles_.size());
}

void PlanarParticleFilter::Inject(double probability, const BeaconSighting* sightings, int count,
                                  Rng& rng) {
  const RecoveryParams& rec = params_.recovery;
  // Sightings usable for sensor resetting: known beacons within range.
  usable_.clear();
  for (int k = 0; k < count; ++k)
    if (UsableBeacon(params_.sensor, map_, sightings[k]) != nullptr) usable_.push_back(&sightings[k]);
  for (Eigen::Index i = 0; i < particles_.size(); ++i) {
    if (rng.Uniform() >= probability) continue;
    Pose2 p;
    if (rec.injection == InjectionType::kSightings && !usable_.empty()) {
      const BeaconSighting* z = usable_[rng.Below(usable_.size())];
      const double sr = params_.sensor.RangeSigma(SightingRange(*z));
      p = params_.sensor.range_bearing_only
              ? PoseFromRangeBearing(*map_.Find(z->id), *z, camera_in_base_, sr, rng)
              : PoseFromSighting(*map_.Find(z->id), *z, camera_in_base_,
                                 rec.injection_bearing_sigma_rad, sr, rng);
    } else {
      p = free_space_.Sample(rng);
    }
    particles_.x_m[i] = p.x_m;
    particles_.y_m[i] = p.y_m;
    particles_.heading_rad[i] = p.heading_rad;
    if (params_.variance_lag > 0) lineage_.Replaced(i);
  }
  trig_valid_ = false;
  mean_sums_valid_ = false;
}

PoseBelief PlanarParticleFilter::Estimate() {
  PoseBelief b = Moments();
  b.mean_error = params_.variance_lag > 0 ? lineage_.MeanCovariance(weight_, particles_, b.mean)
                                          : Eigen::Matrix3d::Zero();
  b.covariance = b.spread + b.mean_error;
  return b;
}

PoseBelief PlanarParticleFilter::Moments() {
  EnsureTrig();
  double m[9];
  const Eigen::Index n = particles_.size();
  auto moments = [&](Eigen::Index begin, Eigen::Index end, const double* sums, double out[9]) {
    simd::Dispatch(simd::PoseMomentsBaseline, simd::PoseMomentsAvx2, simd::PoseMomentsAvx512,
                   weight_.data() + begin, particles_.x_m.data() + begin,
                   particles_.y_m.data() + begin, particles_.heading_rad.data() + begin,
                   heading_cos_.data() + begin, heading_sin_.data() + begin,
                   static_cast<std::size_t>(end - begin), sums, out);
  };
  constexpr Eigen::Index kMaxBlocks = 256;  // on the stack; more blocks: one pass
  if (UsesParticleBlocks(n) && ParticleBlockCount(n) <= kMaxBlocks) {
    // In blocks, in parallel: the mean's sums (unless the normalisation left them), then each
    // block's covariance sums about that mean, added in block order.
    const Eigen::Index blocks = ParticleBlockCount(n);
    double part[kMaxBlocks][9];
    double sums[4];
    if (mean_sums_valid_) {
      for (int k = 0; k < 4; ++k) sums[k] = mean_sums_[k];
    } else {
      ForEachParticleBlock(n, [&](Eigen::Index b, Eigen::Index begin, Eigen::Index end) {
        MeanSums(weight_.data() + begin, particles_.x_m.data() + begin,
                 particles_.y_m.data() + begin, heading_cos_.data() + begin,
                 heading_sin_.data() + begin, static_cast<std::size_t>(end - begin), part[b]);
      });
      for (int k = 0; k < 4; ++k) {
        sums[k] = 0.0;
        for (Eigen::Index b = 0; b < blocks; ++b) sums[k] += part[b][k];
      }
    }
    ForEachParticleBlock(n, [&](Eigen::Index b, Eigen::Index begin, Eigen::Index end) {
      moments(begin, end, sums, part[b]);
    });
    for (int k = 0; k < 3; ++k) m[k] = part[0][k];  // every block's mean is the one from sums
    for (int k = 3; k < 9; ++k) {
      m[k] = 0.0;
      for (Eigen::Index b = 0; b < blocks; ++b) m[k] += part[b][k];
    }
  } else {
    moments(0, n, mean_sums_valid_ ? mean_sums_ : nullptr, m);
  }
  PoseBelief b;
  b.mean = {m[0], m[1], m[2]};
  Eigen::Matrix3d& c = b.spread;
  c(0, 0) = m[3];
  c(1, 1) = m[4];
  c(2, 2) = m[5];
  c(0, 1) = c(1, 0) = m[6];
  c(0, 2) = c(2, 0) = m[7];
  c(1, 2) = c(2, 1) = m[8];
  b.mean_error.setZero();
  b.covariance = c;
  return b;
}

}  // namespace mcb
