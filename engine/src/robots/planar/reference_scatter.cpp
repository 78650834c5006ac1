// Reference scatter (reference_scatter.h). Robust scale: Rousseeuw and Croux (1993), MAD x 1.4826
// for a Gaussian; the window fit is the 2-D rigid alignment with the rotation from the headings.
#include "mcb/robots/planar/reference_scatter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "mcb/core/angle.h"
#include "mcb/core/input_error.h"
#include "mcb/stats/robust.h"

namespace mcb {
namespace {

}  // namespace

ReferenceScatter EstimateReferenceScatter(const PlanarRun& run, const ReferenceScatterOptions& o) {
  std::vector<std::size_t> good;
  for (std::size_t k = 0; k < run.steps.size(); ++k)
    if (run.steps[k].reference_valid) good.push_back(k);
  std::array<std::vector<double>, 3> res;
  std::size_t lo = 0, hi = 0;  // window [lo, hi) into `good`
  for (std::size_t c = 0; c < good.size(); ++c) {
    const double tc = run.steps[good[c]].time_s;
    while (run.steps[good[lo]].time_s < tc - o.half_window_s) ++lo;
    while (hi < good.size() && run.steps[good[hi]].time_s <= tc + o.half_window_s) ++hi;
    const std::size_t n = hi - lo;
    if (n < static_cast<std::size_t>(std::max(2, o.min_window_steps))) continue;
    double sc = 0.0, ss = 0.0;
    for (std::size_t i = lo; i < hi; ++i) {
      const PlanarStep& s = run.steps[good[i]];
      const double d = AngleDiff(s.reference.heading_rad, s.odom.heading_rad);
      sc += std::cos(d);
      ss += std::sin(d);
    }
    const double phi = std::atan2(ss, sc), cp = std::cos(phi), sp = std::sin(phi);
    double tx = 0.0, ty = 0.0;
    for (std::size_t i = lo; i < hi; ++i) {
      const PlanarStep& s = run.steps[good[i]];
      tx += s.reference.x_m - (cp * s.odom.x_m - sp * s.odom.y_m);
      ty += s.reference.y_m - (sp * s.odom.x_m + cp * s.odom.y_m);
    }
    const double dn = static_cast<double>(n);
    tx /= dn;
    ty /= dn;
    const PlanarStep& s = run.steps[good[c]];
    const double scale = std::sqrt(dn / (dn - 1.0));
    res[0].push_back(scale * (s.reference.x_m - (cp * s.odom.x_m - sp * s.odom.y_m + tx)));
    res[1].push_back(scale * (s.reference.y_m - (sp * s.odom.x_m + cp * s.odom.y_m + ty)));
    res[2].push_back(scale * AngleDiff(s.reference.heading_rad, WrapAngle(s.odom.heading_rad + phi)));
  }
  ReferenceScatter out;
  out.rule = "SLAM pose scatter about the odometry laid rigidly onto it within +-" + Num(o.half_window_s) +
             " s (robust sigma per component)";
  if (res[0].size() < 10) return out;
  out.residuals = res[0].size();
  for (int i = 0; i < 3; ++i) {
    const double sigma = MadSigma(res[static_cast<std::size_t>(i)]);
    out.covariance(i, i) = sigma * sigma;
  }
  return out;
}

}  // namespace mcb
