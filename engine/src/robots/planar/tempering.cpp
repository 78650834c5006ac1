// Progressive correction: the stage exponent by bisection on the effective sample size.
#include "mcb/robots/planar/tempering.h"

#include <algorithm>

#include "mcb/robots/planar/resample.h"

namespace mcb {

double TemperingExponent(const Eigen::ArrayXd& base, const Eigen::ArrayXd& loglik, double max_phi,
                         double target_ess, Eigen::ArrayXd* scratch_lw, Eigen::ArrayXd* scratch_w) {
  // Whether NormalizeWeights(base + phi loglik)'s ESS reaches the target, as that ESS decides.
  auto reaches = [&](double phi) {
    return TemperedEssAtLeast(base, loglik, phi, target_ess, scratch_lw, scratch_w);
  };
  if (reaches(max_phi)) return max_phi;
  // ESS(0) is the base's; ESS falls as phi grows (more of the likelihood's contrast).
  double lo = 0.0, hi = max_phi;
  for (int i = 0; i < 8; ++i) {
    const double mid = 0.5 * (lo + hi);
    (reaches(mid) ? lo : hi) = mid;
  }
  return std::max(lo, max_phi * 0x1p-8);  // always some progress
}

}  // namespace mcb
