// Consistency tests (consistency.h): Bar-Shalom, Li and Kirubarajan (2001), sec. 5.4.2, the
// NEES, NIS and innovation-whiteness tests over Monte Carlo runs; Wilson and Hilferty (1931)
// for chi-square quantiles of many degrees of freedom.
#include "mcb/stats/consistency.h"

#include <algorithm>
#include <cmath>

#include "mcb/stats/chi_square.h"

namespace mcb {
namespace {

constexpr double kZ975 = 1.959963984540054;
constexpr std::uint64_t kExactQuantileDof = 200;

// The p quantile of chi-square(dof) / dof by Wilson-Hilferty: (chi2/dof)^(1/3) is about normal
// with mean 1 - 2/(9 dof) and variance 2/(9 dof).
double WilsonHilfertyPerDof(double z, double dof) {
  const double v = 2.0 / (9.0 * dof);
  const double c = 1.0 - v + z * std::sqrt(v);
  return c * c * c;
}

}  // namespace

std::string_view VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kConsistent: return "consistent";
    case Verdict::kOptimistic: return "optimistic";
    case Verdict::kPessimistic: return "pessimistic";
    case Verdict::kNone: return "none";
  }
  return "none";
}

MeanPerDofInterval ChiSquareMeanInterval95(std::uint64_t dof) {
  MeanPerDofInterval i;
  if (dof == 0) return i;
  const double d = static_cast<double>(dof);
  if (dof <= kExactQuantileDof) {
    const int k = static_cast<int>(dof);
    i.lo = ChiSquareQuantile(0.025, k) / d;
    i.hi = ChiSquareQuantile(0.975, k) / d;
  } else {
    i.lo = WilsonHilfertyPerDof(-kZ975, d);
    i.hi = WilsonHilfertyPerDof(kZ975, d);
  }
  return i;
}

ChiSquareMeanTest TestMeanPerDof(double mean_per_dof, std::uint64_t dof) {
  ChiSquareMeanTest t;
  t.mean_per_dof = mean_per_dof;
  t.dof = dof;
  if (dof == 0 || !std::isfinite(mean_per_dof)) return t;
  t.interval = ChiSquareMeanInterval95(dof);
  if (mean_per_dof > t.interval.hi) t.verdict = Verdict::kOptimistic;
  else if (mean_per_dof < t.interval.lo) t.verdict = Verdict::kPessimistic;
  else t.verdict = Verdict::kConsistent;
  return t;
}

void StepNeesSums::Add(const TrialOutcome& o) {
  if (o.nees_stride == 0) return;
  dof = std::max(dof, static_cast<int>(o.Get(Metric::kNeesDof) > 0 ? o.Get(Metric::kNeesDof) : 0));
  for (std::size_t i = 0; i < o.nees_micro.size(); ++i) {
    if (o.nees_micro[i] < 0) continue;
    StepNeesCell& c = steps[static_cast<std::uint64_t>(i) * o.nees_stride];
    c.sum_micro += o.nees_micro[i];
    ++c.trials;
  }
}

void StepNeesSums::Merge(const StepNeesSums& other) {
  dof = std::max(dof, other.dof);
  for (const auto& [step, cell] : other.steps) {
    StepNeesCell& c = steps[step];
    c.sum_micro += cell.sum_micro;
    c.trials += cell.trials;
  }
}

StepNeesTest TestSteps(const StepNeesSums& sums) {
  StepNeesTest t;
  if (sums.dof <= 0) return t;
  std::map<std::uint64_t, MeanPerDofInterval> intervals;  // by trial count
  for (const auto& [step, cell] : sums.steps) {
    if (cell.trials == 0) continue;
    auto it = intervals.find(cell.trials);
    if (it == intervals.end())
      it = intervals.emplace(cell.trials, ChiSquareMeanInterval95(cell.trials * static_cast<std::uint64_t>(sums.dof)))
               .first;
    const double anees = static_cast<double>(cell.sum_micro) * 1e-6 / static_cast<double>(cell.trials);
    ++t.steps;
    if (anees >= it->second.lo && anees <= it->second.hi) ++t.inside;
  }
  if (t.steps > 0) t.fraction = static_cast<double>(t.inside) / static_cast<double>(t.steps);
  return t;
}

PointConsistency TestPoint(std::span<const TrialOutcome> outcomes, const StepNeesSums& sums) {
  PointConsistency pc;
  double nees_sum = 0.0, nees_ref_sum = 0.0, nis_weighted = 0.0, nis_dof = 0.0, rho_sum = 0.0, inv_pairs = 0.0;
  std::uint64_t nees_trials = 0, nees_ref_trials = 0, rho_trials = 0;
  int nees_dof = 0;
  for (const TrialOutcome& o : outcomes) {
    const double nees = o.Get(Metric::kNeesMean), n = o.Get(Metric::kNeesDof);
    if (std::isfinite(nees) && n >= 1.0) {
      nees_sum += nees;
      ++nees_trials;
      nees_dof = std::max(nees_dof, static_cast<int>(n));
      if (const double ref = o.Get(Metric::kNeesRefMean); std::isfinite(ref)) {
        nees_ref_sum += ref;
        ++nees_ref_trials;
      }
    }
    const double nis = o.Get(Metric::kNisMean), d = o.Get(Metric::kNisDof);
    if (std::isfinite(nis) && d >= 1.0) {
      nis_weighted += nis * d;
      nis_dof += d;
    }
    const double rho = o.Get(Metric::kNisAutocorr), pairs = o.Get(Metric::kNisPairs);
    if (std::isfinite(rho) && pairs >= 1.0) {
      rho_sum += rho;
      inv_pairs += 1.0 / pairs;
      ++rho_trials;
    }
  }
  if (nees_trials > 0) {
    pc.nees = TestMeanPerDof(nees_sum / static_cast<double>(nees_trials),
                             nees_trials * static_cast<std::uint64_t>(nees_dof));
    pc.nees.samples = nees_trials;
  }
  if (nees_ref_trials > 0) {
    pc.nees_reference = TestMeanPerDof(nees_ref_sum / static_cast<double>(nees_ref_trials),
                                       nees_ref_trials * static_cast<std::uint64_t>(nees_dof));
    pc.nees_reference.samples = nees_ref_trials;
  }
  if (nis_dof > 0.0) {
    const auto dof = static_cast<std::uint64_t>(std::llround(nis_dof));
    pc.nis = TestMeanPerDof(nis_weighted / nis_dof, dof);
    pc.nis.samples = dof;
  }
  if (rho_trials > 0) {
    const double m = static_cast<double>(rho_trials);
    pc.whiteness.trials = rho_trials;
    pc.whiteness.autocorr = rho_sum / m;
    pc.whiteness.bound95 = kZ975 * std::sqrt(inv_pairs) / m;
    pc.whiteness.white = std::fabs(pc.whiteness.autocorr) <= pc.whiteness.bound95;
  }
  pc.steps = TestSteps(sums);
  return pc;
}

}  // namespace mcb
