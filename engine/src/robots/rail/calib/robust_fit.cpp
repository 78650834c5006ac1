// IRLS M-estimation (Huber, "Robust Statistics" 1981, 7.8; Holland and Welsch 1977) with a
// redescending final stage, as recommended by Maronna, Martin and Yohai, "Robust Statistics:
// Theory and Methods" (2006), 4.4: a monotone estimate first, then the biweight from it.
#include "mcb/robots/rail/calib/robust_fit.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mcb/robots/rail/calib/outlier_rules.h"

namespace mcb {
namespace {

std::vector<double> Residuals(RailCurve curve, const std::vector<double>& p,
                              const std::vector<double>& x, const std::vector<double>& z) {
  std::vector<double> r(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) r[i] = z[i] - EvalRailCurve(curve, p, x[i]);
  return r;
}

std::vector<double> Start(RailCurve curve, const std::vector<double>& x,
                          const std::vector<double>& z, const std::vector<double>& w,
                          std::vector<double> p0) {
  if (curve == RailCurve::kInverse && p0.empty()) return InitialInverseParams(x, z, w);
  return p0;
}

double SigmaAt(double s0, double s1, double x, double floor) {
  return std::max(floor, s0 + s1 * x);
}

}  // namespace

void FitSigmaLine(const std::vector<double>& x, const std::vector<double>& r,
                  const std::vector<bool>& mask, double* s0, double* s1) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double k = std::sqrt(std::numbers::pi / 2.0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!mask[i]) continue;
    const double y = std::abs(r[i]) * k;
    n += 1;
    sx += x[i];
    sy += y;
    sxx += x[i] * x[i];
    sxy += x[i] * y;
  }
  if (n < 2) {
    *s0 = n > 0 ? sy / n : 0.0;
    *s1 = 0.0;
    return;
  }
  const double det = n * sxx - sx * sx;
  *s1 = det > 1e-12 ? (n * sxy - sx * sy) / det : 0.0;
  *s0 = (sy - *s1 * sx) / n;
}

RobustFitResult RobustFitCurve(RailCurve curve, const std::vector<double>& x,
                               const std::vector<double>& z, std::vector<double> p0,
                               const RobustFitOptions& options) {
  const std::size_t n = x.size();
  RobustFitResult out;
  std::vector<double> w(n, 1.0);
  std::vector<double> p = Start(curve, x, z, w, std::move(p0));
  const std::vector<double> p_start = p;
  double s0 = 0.0, s1 = 0.0;
  std::vector<double> r;
  if (options.rule == OutlierRule::kModifiedZ) {
    const std::vector<bool> in = LocalModifiedZInliers(x, z);
    for (std::size_t i = 0; i < n; ++i) w[i] = in[i] ? 1.0 : 0.0;
    if (curve == RailCurve::kInverse) p = InitialInverseParams(x, z, w);
    p = FitCurve(options.method, curve, x, z, w, p).params;
    r = Residuals(curve, p, x, z);
    out.inlier = in;
    FitSigmaLine(x, r, in, &s0, &s1);
  } else {
    // Stage 0: L1 by IRLS (weights 1/|r|), breakdown 50% in z.
    for (int it = 0; it < 8; ++it) {
      p = FitCurveLm(curve, x, z, w, p, 30).params;
      r = Residuals(curve, p, x, z);
      const double floor = std::max(1e-9, 1e-3 * MadSigma(r));
      for (std::size_t i = 0; i < n; ++i) w[i] = 1.0 / std::max(std::abs(r[i]), floor);
    }
    // Stages 1-2: Huber then Tukey on residuals standardised by sigma(x).
    std::vector<bool> mask(n, true);
    for (int stage = 1; stage <= 2; ++stage) {
      for (int it = 0; it < 8; ++it) {
        r = Residuals(curve, p, x, z);
        const double mad = MadSigma(r);
        for (std::size_t i = 0; i < n; ++i) mask[i] = std::abs(r[i]) <= 3.0 * mad || it > 0;
        if (it == 0) {
          FitSigmaLine(x, r, mask, &s0, &s1);
        }
        const double floor = std::max(1e-9, 0.2 * mad);
        for (std::size_t i = 0; i < n; ++i) {
          const double u = r[i] / SigmaAt(s0, s1, x[i], floor);
          const double wu = stage == 1 ? HuberWeight(u) : TukeyWeight(u);
          w[i] = wu / (SigmaAt(s0, s1, x[i], floor) * SigmaAt(s0, s1, x[i], floor));
        }
        p = FitCurveLm(curve, x, z, w, p, 50).params;
        r = Residuals(curve, p, x, z);
        std::vector<bool> in(n);
        for (std::size_t i = 0; i < n; ++i)
          in[i] = std::abs(r[i]) <= options.inlier_sigmas * SigmaAt(s0, s1, x[i], floor);
        FitSigmaLine(x, r, in, &s0, &s1);
      }
    }
    // Final: the chosen method on the inliers, unweighted within sigma(x).
    r = Residuals(curve, p, x, z);
    const double floor = std::max(1e-9, 0.2 * MadSigma(r));
    out.inlier.assign(n, false);
    for (std::size_t i = 0; i < n; ++i) {
      out.inlier[i] = std::abs(r[i]) <= options.inlier_sigmas * SigmaAt(s0, s1, x[i], floor);
      const double s = SigmaAt(s0, s1, x[i], floor);
      w[i] = out.inlier[i] ? 1.0 / (s * s) : 0.0;
    }
    if (options.method == FitMethod::kGradientDescent) {
      // The report's descent from the same robust start: rescale weights to O(1).
      double wmax = 0.0;
      for (double v : w) wmax = std::max(wmax, v);
      for (double& v : w) v /= std::max(wmax, 1e-300);
      p = curve == RailCurve::kInverse ? InitialInverseParams(x, z, w) : p_start;
    }
    p = FitCurve(options.method, curve, x, z, w, p).params;
    r = Residuals(curve, p, x, z);
    FitSigmaLine(x, r, out.inlier, &s0, &s1);
  }
  out.params = p;
  out.sigma0 = s0;
  out.sigma1 = s1;
  double ss = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!out.inlier[i]) continue;
    ++out.inliers;
    ss += r[i] * r[i];
  }
  out.inlier_rms = out.inliers > 0 ? std::sqrt(ss / out.inliers) : 0.0;
  return out;
}

}  // namespace mcb
