#include "mcb/runner/comparison.h"

#include <algorithm>
#include <cmath>

#include "mcb/core/random.h"
#include "mcb/stats/summary.h"

namespace mcb {
namespace {

double PointMean(const PointResult& p, Metric m) {
  RunningMoments acc;
  for (const auto& o : p.outcomes)
    if (!std::isnan(o.Get(m))) acc.Add(o.Get(m));
  return acc.mean();
}

}  // namespace

PairedDifference Paired(const PointResult& point, const PointResult& reference, Metric metric) {
  std::vector<double> diffs;
  std::size_t j = 0;
  for (std::size_t i = 0; i < point.trial_indices.size(); ++i) {
    while (j < reference.trial_indices.size() && reference.trial_indices[j] < point.trial_indices[i]) ++j;
    if (j == reference.trial_indices.size() || reference.trial_indices[j] != point.trial_indices[i]) continue;
    const double a = point.outcomes[i].Get(metric), b = reference.outcomes[j].Get(metric);
    if (!std::isnan(a) && !std::isnan(b)) diffs.push_back(a - b);
  }
  const Summary s = Summarize(diffs);
  PairedDifference d;
  d.n = s.n;
  d.mean = s.mean;
  d.ci95_lo = s.ci95_lo;
  d.ci95_hi = s.ci95_hi;
  return d;
}

std::vector<MorrisEffect> Morris(const JobResult& result, const SweepDesign& design, Metric metric) {
  std::vector<std::vector<double>> effects(design.parameters.size());
  for (const auto& step : design.morris) {
    if (step.to >= result.points.size() || step.from >= result.points.size()) continue;
    const double y0 = PointMean(result.points[step.from], metric);
    const double y1 = PointMean(result.points[step.to], metric);
    if (std::isfinite(y0) && std::isfinite(y1)) effects[step.parameter].push_back((y1 - y0) / step.delta);
  }
  std::vector<MorrisEffect> out;
  Rng rng = MakeStream(design.seed, 0, Purpose::kSweep, /*substream=*/2);
  constexpr int kBootstrap = 1000;
  for (std::size_t k = 0; k < effects.size(); ++k) {
    const auto& ee = effects[k];
    MorrisEffect e;
    e.parameter = k;
    e.r = ee.size();
    if (ee.empty()) {
      e.mu = e.mu_star = e.sigma = e.mu_star_lo = e.mu_star_hi = std::nan("");
      out.push_back(e);
      continue;
    }
    RunningMoments m, abs_m;
    for (double x : ee) {
      m.Add(x);
      abs_m.Add(std::fabs(x));
    }
    e.mu = m.mean();
    e.mu_star = abs_m.mean();
    e.sigma = ee.size() > 1 ? m.stddev() : std::nan("");
    std::vector<double> boots(kBootstrap);
    for (double& b : boots) {
      double sum = 0;
      for (std::size_t i = 0; i < ee.size(); ++i) sum += std::fabs(ee[rng.Below(ee.size())]);
      b = sum / static_cast<double>(ee.size());
    }
    std::sort(boots.begin(), boots.end());
    e.mu_star_lo = PercentileSorted(boots, 0.025);
    e.mu_star_hi = PercentileSorted(boots, 0.975);
    out.push_back(e);
  }
  return out;
}

}  // namespace mcb
