// Modelled speeds; the report's rule is Eq. 3 of the ENMT482 report (section 1.3).
#include <cstddef>

#include "mcb/robots/rail/rail_models.h"

namespace mcb {

const char* RailDriftName(RailDrift drift) {
  switch (drift) {
    case RailDrift::kAbsolute: return "absolute";
    case RailDrift::kPerMetre: return "per_metre";
    case RailDrift::kProportional: return "proportional";
  }
  return "absolute";
}

std::vector<double> ModelledSpeeds(const RailMotionModel& model, const std::vector<double>& time_s,
                                   const std::vector<double>& command_mps) {
  const std::size_t n = time_s.size();
  std::vector<double> s(n, 0.0);
  if (model.kind == RailMotionKind::kCommand) {
    for (std::size_t k = 0; k < n; ++k) s[k] = command_mps[k];
  } else if (model.kind == RailMotionKind::kReport) {
    double ti = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double u = command_mps[k];
      if (k > 0 && u == command_mps[k - 1]) ti += 0.01; else ti = 0.0;
      s[k] = u > 0 ? (0.77 + 0.005 * ti) * u : u < 0 ? (0.77 - 0.005 * ti) * u : 0.0;
    }
  } else {
    std::size_t j = 0;  // latest row with time <= t_k - lag
    for (std::size_t k = 0; k < n; ++k) {
      const double t = time_s[k] - model.lag_s;
      while (j + 1 < n && time_s[j + 1] <= t) ++j;
      s[k] = time_s[j] <= t ? model.gain * command_mps[j] : 0.0;
    }
  }
  return s;
}

}  // namespace mcb
