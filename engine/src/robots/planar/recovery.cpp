// Augmented MCL averages: Thrun, Burgard & Fox, Probabilistic Robotics (2005), Table 8.3.
// Sensor resetting: Lenser & Veloso, "Sensor resetting localization for poorly modelled mobile
// robots", ICRA 2000.
#include "mcb/robots/planar/recovery.h"

#include <algorithm>
#include <cmath>

#include "robots/planar/fast_math_inline.h"
#include "robots/planar/simd_kernels.h"

namespace mcb {

namespace {

MCB_KERNEL_INLINE bool SumExpScaledColumn(const double* l, double scale, std::size_t n,
                                          double* sum) {
  using fast::V4d;
  V4d total{};
  fast::V4m outside{};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const V4d v = fast::Load4(l + i) * scale;
    outside |= ~(v <= 0.0);  // NaN too
    total += fast::ExpNonPositive4(v);
  }
  if (i < n) {
    const V4d v = fast::LoadTail4(l + i, n - i, 0.0) * scale;
    outside |= ~(v <= 0.0);  // NaN too
    const V4d e = fast::ExpNonPositive4(v);
    double t[4] = {0.0, 0.0, 0.0, 0.0};
    for (std::size_t k = 0; k < n - i; ++k) t[k] = e[k];  // the padding's exp(0) left out
    total += fast::Load4(t);
  }
  if (fast::Any4(outside)) return false;
  *sum = fast::Total(total);
  return true;
}

}  // namespace

namespace simd {
bool SumExpScaledBaseline(const double* l, double scale, std::size_t n, double* sum) {
  return SumExpScaledColumn(l, scale, n, sum);
}
MCB_TARGET_AVX2 bool SumExpScaledAvx2(const double* l, double scale, std::size_t n, double* sum) {
  return SumExpScaledColumn(l, scale, n, sum);
}
MCB_TARGET_AVX512 bool SumExpScaledAvx512(const double* l, double scale, std::size_t n,
                                          double* sum) {
  return SumExpScaledColumn(l, scale, n, sum);
}
}  // namespace simd

double LikelihoodAverages::Update(double w_avg, double alpha_slow, double alpha_fast, double cap) {
  if (w_slow_ == 0.0 && w_fast_ == 0.0) {
    // First measurement: start both averages at it (Table 8.3 starts at 0, which makes the
    // first steps' ratio meaningless).
    w_slow_ = w_avg;
    w_fast_ = w_avg;
    return 0.0;
  }
  w_slow_ += alpha_slow * (w_avg - w_slow_);
  w_fast_ += alpha_fast * (w_avg - w_fast_);
  if (!(w_slow_ > 0.0)) return 0.0;
  return std::clamp(1.0 - w_fast_ / w_slow_, 0.0, cap);
}

Pose2 PoseFromSighting(const Beacon& beacon, const BeaconSighting& z, const Pose2& camera_in_base,
                       double bearing_sigma_rad, double range_sigma_m, Rng& rng) {
  // Camera pose in the map: beacon (+) inverse(sighting).
  const Pose2 sighting{z.x_m, z.y_m, z.heading_rad};
  const Pose2 camera = Compose(beacon.pose, Inverse(sighting));
  const double range = std::hypot(z.x_m, z.y_m) + range_sigma_m * rng.Normal();
  const double bearing = std::atan2(z.y_m, z.x_m);
  // Direction camera -> beacon in the map, turned by the noise.
  const double psi = camera.heading_rad + bearing + bearing_sigma_rad * rng.Normal();
  const Pose2 turned{beacon.pose.x_m - range * std::cos(psi), beacon.pose.y_m - range * std::sin(psi),
                     WrapAngle(psi - bearing)};
  return Compose(turned, Inverse(camera_in_base));
}

Pose2 PoseFromRangeBearing(const Beacon& beacon, const BeaconSighting& z,
                           const Pose2& camera_in_base, double range_sigma_m, Rng& rng) {
  const double range = std::hypot(z.x_m, z.y_m) + range_sigma_m * rng.Normal();
  const double bearing = std::atan2(z.y_m, z.x_m);
  const double heading = rng.Uniform(-3.141592653589793, 3.141592653589793);
  const Pose2 camera{beacon.pose.x_m - range * std::cos(heading + bearing),
                     beacon.pose.y_m - range * std::sin(heading + bearing), heading};
  return Compose(camera, Inverse(camera_in_base));
}

}  // namespace mcb
