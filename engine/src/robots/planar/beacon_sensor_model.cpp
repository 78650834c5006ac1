// Range-bearing beacon likelihood (Thrun, Burgard & Fox, Probabilistic Robotics, Table 6.4,
// landmark_model_known_correspondence), with the bearing and orientation terms in von Mises form
// (Mardia & Jupp, Directional Statistics, 2000, Sec. 3.5: kappa ~ 1 / sigma^2) and a robust floor
// on each sighting's log-likelihood (a mixture with a uniform outlier density, Thrun Sec. 6.3).
#include "mcb/robots/planar/beacon_sensor_model.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>

#include "robots/planar/particle_blocks.h"
#include "robots/planar/simd_kernels.h"

namespace mcb {

namespace {

// One sighting over every particle: the camera pose of the particle (p (+) camera_in_base, from
// cos/sin of its heading), the beacon in that camera frame, and the floored log-likelihood.
// The step's first sighting starts the sum (0 + v, what adding to a zeroed column gives, so no
// pass zeroes it) and its last adds the sum to the log-weights in the same pass.
template <bool kFirst, bool kLast>
MCB_KERNEL_INLINE bool SightingColumns(const simd::SightingTerms& z, const double* __restrict x,
                                       const double* __restrict y, const double* __restrict cos_h,
                                       const double* __restrict sin_h,
                                       double* __restrict step_loglik,
                                       double* __restrict log_weight, std::size_t n) {
  std::uint64_t above_floor = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double hc = cos_h[i], hs = sin_h[i];
    const double cam_x = x[i] + z.cam_x_m * hc - z.cam_y_m * hs;
    const double cam_y = y[i] + z.cam_x_m * hs + z.cam_y_m * hc;
    const double c = hc * z.cam_cos - hs * z.cam_sin;  // cos(heading + camera heading)
    const double sn = hs * z.cam_cos + hc * z.cam_sin;
    const double dx = z.beacon_x_m - cam_x, dy = z.beacon_y_m - cam_y;
    // Beacon position in the particle's camera frame.
    const double rel_x = c * dx + sn * dy, rel_y = -sn * dx + c * dy;
    const double r_pred = std::sqrt(dx * dx + dy * dy);
    const double cos_eb = (rel_x * z.ux + rel_y * z.uy) / std::max(r_pred, 1e-9);
    const double er = z.range_m - r_pred;
    // Orientation: e_t = z.heading - (b.heading - cam_heading) = cam_heading + d.
    const double cos_et = c * z.cos_d - sn * z.sin_d;
    const double ll =
        -0.5 * er * er * z.inv_var_r + z.kappa_b * (cos_eb - 1.0) + z.kappa_t * (cos_et - 1.0);
    above_floor |= ll > z.floor ? 1 : 0;
    const double sum = (kFirst ? 0.0 : step_loglik[i]) + std::max(ll, z.floor);
    step_loglik[i] = sum;
    if constexpr (kLast) log_weight[i] += sum;
  }
  return above_floor != 0;
}

MCB_KERNEL_INLINE bool SightingBody(const simd::SightingTerms& z, const double* x, const double* y,
                                    const double* cos_h, const double* sin_h, double* step_loglik,
                                    double* log_weight, bool first, std::size_t n) {
  if (first) {
    return log_weight != nullptr
               ? SightingColumns<true, true>(z, x, y, cos_h, sin_h, step_loglik, log_weight, n)
               : SightingColumns<true, false>(z, x, y, cos_h, sin_h, step_loglik, log_weight, n);
  }
  return log_weight != nullptr
             ? SightingColumns<false, true>(z, x, y, cos_h, sin_h, step_loglik, log_weight, n)
             : SightingColumns<false, false>(z, x, y, cos_h, sin_h, step_loglik, log_weight, n);
}

}  // namespace

namespace simd {
bool AddSightingLogLikBaseline(const SightingTerms& z, const double* x, const double* y,
                               const double* cos_h, const double* sin_h, double* step_loglik,
                               double* log_weight, bool first, std::size_t n) {
  return SightingBody(z, x, y, cos_h, sin_h, step_loglik, log_weight, first, n);
}
MCB_TARGET_AVX2 bool AddSightingLogLikAvx2(const SightingTerms& z, const double* x, const double* y,
                                           const double* cos_h, const double* sin_h,
                                           double* step_loglik, double* log_weight, bool first,
                                           std::size_t n) {
  return SightingBody(z, x, y, cos_h, sin_h, step_loglik, log_weight, first, n);
}
MCB_TARGET_AVX512 bool AddSightingLogLikAvx512(const SightingTerms& z, const double* x,
                                               const double* y, const double* cos_h,
                                               const double* sin_h, double* step_loglik,
                                               double* log_weight, bool first, std::size_t n) {
  return SightingBody(z, x, y, cos_h, sin_h, step_loglik, log_weight, first, n);
}
}  // namespace simd

void SensorScratch::Resize(Eigen::Index n) { step_loglik.resize(n); }

int ClosestUsableSighting(const BeaconSensorParams& params, const BeaconMap& map,
                          const BeaconSighting* sightings, int count) {
  int best = -1;
  double best_r = INFINITY;
  for (int k = 0; k < count; ++k) {
    const double r = SightingRange(sightings[k]);
    if (UsableBeacon(params, map, sightings[k]) != nullptr && r < best_r) {
      best_r = r;
      best = k;
    }
  }
  return best;
}

SightingCounts WeighSightings(const BeaconSensorParams& prm, const BeaconMap& map,
                              const Pose2& cam, const BeaconSighting* sightings, int count,
                              const Eigen::ArrayXd& hc, const Eigen::ArrayXd& hs,
                              PlanarParticles& p, SensorScratch& s,
                              const VarianceFactors* factors) {
  SightingCounts counts;
  const Eigen::Index n = p.size();
  s.Resize(n);
  if (count <= 0) {
    s.step_loglik.setZero();
    return counts;
  }

  // Which sightings take part.
  int first = 0, last = count;  // [first, last)
  if (prm.weighting == SightingWeighting::kClosest && count > 1) {
    const int best = ClosestUsableSighting(prm, map, sightings, count);
    counts.rejected = best < 0 ? count : count - 1;
    if (best < 0) {
      s.step_loglik.setZero();
      return counts;
    }
    first = best;
    last = best + 1;
  }
  // The last usable sighting adds the step's sum to the log-weights (SightingColumns).
  int last_usable = -1;
  for (int k = first; k < last; ++k)
    if (UsableBeacon(prm, map, sightings[k]) != nullptr) last_usable = k;
  if (last_usable < 0) {
    s.step_loglik.setZero();
    counts.rejected += last - first;
    return counts;
  }

  simd::SightingTerms terms;
  terms.cam_x_m = cam.x_m;
  terms.cam_y_m = cam.y_m;
  terms.cam_cos = std::cos(cam.heading_rad);
  terms.cam_sin = std::sin(cam.heading_rad);
  terms.floor = prm.loglik_floor;
  for (int k = first; k < last; ++k) {
    const BeaconSighting& z = sightings[k];
    const Beacon* b = UsableBeacon(prm, map, z);
    const double r_obs = SightingRange(z);
    if (b == nullptr) {
      ++counts.rejected;
      continue;
    }
    terms.inv_var_r = 1.0 / prm.RangeVariance(r_obs);
    terms.kappa_b = 1.0 / prm.BearingVariance(r_obs);
    if (factors != nullptr) {
      terms.inv_var_r /= factors[k].range;
      terms.kappa_b /= factors[k].bearing;
    }
    terms.kappa_t = prm.use_orientation ? 1.0 / prm.HeadingVariance(r_obs) : 0.0;
    terms.range_m = r_obs - prm.range_bias_m;
    terms.ux = z.x_m / r_obs;  // observed direction as a unit vector in the camera frame
    terms.uy = z.y_m / r_obs;
    if (prm.bearing_bias_rad != 0.0) {  // rotate the observed direction by -bias
      const double cb = std::cos(prm.bearing_bias_rad), sb = std::sin(prm.bearing_bias_rad);
      const double ux = terms.ux, uy = terms.uy;
      terms.ux = cb * ux + sb * uy;
      terms.uy = -sb * ux + cb * uy;
    }
    const double d = z.heading_rad - b->pose.heading_rad;
    terms.cos_d = std::cos(d);
    terms.sin_d = std::sin(d);
    terms.beacon_x_m = b->pose.x_m;
    terms.beacon_y_m = b->pose.y_m;
    double* log_weight = k == last_usable ? p.log_weight.data() : nullptr;
    auto weigh = [&](Eigen::Index begin, Eigen::Index end) {
      return simd::Dispatch(simd::AddSightingLogLikBaseline, simd::AddSightingLogLikAvx2,
                            simd::AddSightingLogLikAvx512, terms, p.x_m.data() + begin,
                            p.y_m.data() + begin, hc.data() + begin, hs.data() + begin,
                            s.step_loglik.data() + begin,
                            log_weight != nullptr ? log_weight + begin : nullptr,
                            counts.weighed == 0, static_cast<std::size_t>(end - begin));
    };
    bool any_above_floor = false;
    if (UsesParticleBlocks(n)) {  // elementwise: the same bits in blocks, in parallel
      std::atomic<bool> any{false};
      ForEachParticleBlock(n, [&](Eigen::Index, Eigen::Index begin, Eigen::Index end) {
        if (weigh(begin, end)) any.store(true, std::memory_order_relaxed);
      });
      any_above_floor = any.load();
    } else {
      any_above_floor = weigh(0, n);
    }
    ++counts.weighed;
    if (any_above_floor) {
      ++counts.used;
    } else {
      ++counts.rejected;
    }
  }
  return counts;
}

}  // namespace mcb
