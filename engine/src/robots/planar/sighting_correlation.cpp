// Variance inflation for serially correlated sightings (the model and its sources:
// sighting_correlation.h).
#include "mcb/robots/planar/sighting_correlation.h"

#include <algorithm>
#include <cmath>

namespace mcb {

double CorrelationInflation(double fraction, double time_s, double dt_s) {
  if (fraction <= 0.0) return 1.0;
  const double q = std::exp(-std::max(dt_s, 0.0) / time_s);
  if (q >= 1.0) return 1e6;
  return std::min(1.0 + 2.0 * fraction * q / (1.0 - q), 1e6);
}

VarianceFactors SightingMemory::Next(const SightingCorrelation& c, int id, double time_s) {
  VarianceFactors f;
  auto it = std::find_if(last_.begin(), last_.end(), [id](const auto& e) { return e.first == id; });
  if (it == last_.end()) {
    last_.emplace_back(id, time_s);
    return f;
  }
  const double dt_s = time_s - it->second;
  f.range = CorrelationInflation(c.range_fraction, c.range_time_s, dt_s);
  f.bearing = CorrelationInflation(c.bearing_fraction, c.bearing_time_s, dt_s);
  it->second = time_s;
  return f;
}

}  // namespace mcb
