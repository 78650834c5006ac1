// Delay by minimising a robust misfit over a grid of lags: the same idea as the peak of the
// cross-correlation (Knapp and Carter, IEEE Trans. ASSP 24(4), 1976), but on the sensor model's
// standardised residuals, so it works for the non-linear IR curves and ignores outliers.
#include "mcb/robots/rail/calib/delay.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mcb/robots/rail/calib/outlier_rules.h"
#include "mcb/robots/rail/calib/smallest_adequate.h"
#include "mcb/core/nan.h"

namespace mcb {

double InterpolateAt(const std::vector<double>& time_s, const std::vector<double>& x_m, double t) {
  if (t <= time_s.front()) return x_m.front();
  if (t >= time_s.back()) return x_m.back();
  const auto it = std::upper_bound(time_s.begin(), time_s.end(), t);
  const std::size_t j = static_cast<std::size_t>(it - time_s.begin());
  const double a = (t - time_s[j - 1]) / (time_s[j] - time_s[j - 1]);
  return x_m[j - 1] + a * (x_m[j] - x_m[j - 1]);
}

DelayEstimate EstimateDelay(const RailSensorModel& model, const std::vector<double>& time_s,
                            const std::vector<double>& truth_m, const std::vector<double>& z,
                            double max_delay_s, double step_s) {
  DelayEstimate best;
  const int steps = static_cast<int>(std::round(max_delay_s / step_s));
  // losses[i][k]: the standardised residual |z_k - h(x(t_k - d_i))| / sigma, clipped at 3 so
  // that outliers weigh alike at every delay (NaN where sample k does not count at d_i).
  std::vector<std::vector<double>> losses;
  std::vector<double> u;
  u.reserve(z.size());
  int best_i = -1;
  for (int i = 0; i <= steps; ++i) {
    const double d = i * step_s;
    std::vector<double>& loss = losses.emplace_back(z.size(), kNaN);
    u.clear();
    for (std::size_t k = 0; k < z.size(); ++k) {
      if (time_s[k] - d < time_s.front()) continue;
      const double x = InterpolateAt(time_s, truth_m, time_s[k] - d);
      if (!model.InRange(x) || !std::isfinite(z[k])) continue;
      u.push_back(std::abs(z[k] - model.Predict(x)) / model.Sigma(x));
      loss[k] = std::min(u.back(), 3.0);
    }
    if (u.size() < 10) continue;
    const double misfit = Median(u);
    if (i == 0) best.misfit_at_zero = misfit;
    if (best_i < 0 || misfit < best.misfit) {
      best.misfit = misfit;
      best.best_fit_delay_s = d;
      best.samples = static_cast<int>(u.size());
      best_i = i;
    }
  }
  if (best_i < 0) return best;
  best.delay_s = SmallestAdequate(losses, best_i) * step_s;
  return best;
}

}  // namespace mcb
