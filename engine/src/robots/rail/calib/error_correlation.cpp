// Fit of a rail sensor's error correlation over position (robots/rail/calib/error_correlation.h).
#include "mcb/robots/rail/calib/error_correlation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace mcb {

ErrorCorrelation FitErrorCorrelation(const RailSensorModel& model, const std::vector<double>& x_m,
                                     const std::vector<double>& z,
                                     const ErrorCorrelationOptions& options) {
  const std::size_t n = std::min(x_m.size(), z.size());
  std::vector<double> u(n, 0.0);
  std::vector<bool> ok(n, false);
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(z[k]) || !model.InRange(x_m[k])) continue;
    u[k] = (z[k] - model.Predict(x_m[k])) / model.Sigma(x_m[k]);
    ok[k] = std::abs(u[k]) <= 3.0;  // the fit's inlier band
  }
  // Bins of |dx| on a log scale from min_dx_m to max_dx_m, 4 per decade.
  constexpr int kBins = 12;
  const double lo = std::log(options.min_dx_m), span = std::log(options.max_dx_m) - lo;
  std::array<double, kBins> suv{}, suu{}, svv{}, sd{};
  std::array<int, kBins> count{};
  ErrorCorrelation out;
  for (std::size_t k = 0; k < n; ++k) {
    if (!ok[k]) continue;
    for (int j = 1; j <= options.max_lag && k + static_cast<std::size_t>(j) < n; ++j) {
      const std::size_t m = k + static_cast<std::size_t>(j);
      if (!ok[m]) continue;
      const double dx = std::abs(x_m[m] - x_m[k]);
      if (dx < options.min_dx_m || dx >= options.max_dx_m) continue;
      const int b = std::min(kBins - 1, static_cast<int>((std::log(dx) - lo) / span * kBins));
      suv[b] += u[k] * u[m];
      suu[b] += u[k] * u[k];
      svv[b] += u[m] * u[m];
      sd[b] += dx;
      ++count[b];
      ++out.pairs;
    }
  }
  std::vector<double> rho, d, w;
  for (int b = 0; b < kBins; ++b) {
    if (count[b] < 20 || !(suu[b] > 0.0 && svv[b] > 0.0)) continue;
    rho.push_back(suv[b] / std::sqrt(suu[b] * svv[b]));
    d.push_back(sd[b] / count[b]);
    w.push_back(count[b]);
  }
  if (rho.empty()) return out;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 40; ++i) {  // L from 2 mm to 1 m
    const double L = 2e-3 * std::pow(500.0, i / 40.0);
    double num = 0.0, den = 0.0;
    for (std::size_t b = 0; b < rho.size(); ++b) {
      const double e = std::exp(-d[b] / L);
      num += w[b] * rho[b] * e;
      den += w[b] * e * e;
    }
    const double c = std::clamp(den > 0.0 ? num / den : 0.0, 0.0, 0.95);
    double sse = 0.0;
    for (std::size_t b = 0; b < rho.size(); ++b) {
      const double r = rho[b] - c * std::exp(-d[b] / L);
      sse += w[b] * r * r;
    }
    if (sse < best) {
      best = sse;
      out.fraction = c;
      out.length_m = c > 0.0 ? L : 0.0;
    }
  }
  return out;
}

double CorrelatedReadingVarianceScale(double fraction, double length_m, double dx_m) {
  if (!(fraction > 0.0 && length_m > 0.0)) return 1.0;
  const double r = std::exp(-std::abs(dx_m) / length_m);
  return 1.0 + 2.0 * fraction * r / std::max(1.0 - r, 1e-9);
}

}  // namespace mcb
