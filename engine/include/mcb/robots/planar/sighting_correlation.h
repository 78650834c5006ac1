#pragma once
// Serially correlated sighting errors. On MRCLAM the range error of one landmark is about 0.9
// correlated between sightings a second apart and still about 0.4 after 6 s (the bearing error
// about 0.4 and 0.3): consecutive sightings of the same landmark repeat most of one error. A
// filter that weighs them as independent counts that error many times and grows overconfident
// where one landmark is in view for long (robots 3 and 5 of dataset 6).
// Model per landmark and quantity (range, bearing): e(t) = c(t) + w(t), c a first-order
// Gauss-Markov process holding `fraction` of the sighting variance with time constant `time_s`,
// w white, so the correlation of two sightings dt apart is rho(dt) = fraction exp(-dt / time_s).
// The variance of the mean of a stream of N sightings dt apart is sigma^2 (1 + 2 sum_k
// rho(k dt)) / N (the integrated autocorrelation time; effective sample size N / (1 + 2 sum
// rho), Geyer 1992; for a constant mean the sample mean is asymptotically as good as any linear
// estimator, Grenander 1954), so the filters weigh each sighting with its variance times
//   1 + 2 fraction q / (1 - q),  q = exp(-dt / time_s),
// dt the time since the previous usable sighting of the same landmark (none: factor 1). A long
// stream is then worth what its effective sample size is; the first sighting of a pass counts
// in full. fraction 0 (the default) is off: factors are exactly 1.
// CorrelationModel::kState instead carries each landmark's correlated part as filter state
// (landmark_error_state.h for the particle filter, the augmented state of planar_ekf.h): exact
// for the AR(1) model, so a short pass is not over-discounted and the differences between
// repeated sightings (which carry the heading) count in full.
#include <utility>
#include <vector>

namespace mcb {

// How the filters account for the correlation (filter field correlation_model).
enum class CorrelationModel {
  kDiscount,  // inflate each repeated sighting's variances (CorrelationInflation)
  kState,     // the correlated part as state: an AR(1) per landmark, range and bearing
};

struct SightingCorrelation {
  double range_fraction = 0.0;  // in [0, 1]; 0: range errors independent
  double range_time_s = 1.0;    // > 0
  double bearing_fraction = 0.0;
  double bearing_time_s = 1.0;
  CorrelationModel model = CorrelationModel::kDiscount;
  bool Active() const { return range_fraction > 0.0 || bearing_fraction > 0.0; }
  bool AsState() const { return Active() && model == CorrelationModel::kState; }
  bool AsDiscount() const { return Active() && model == CorrelationModel::kDiscount; }
};

// Factors on a sighting's range and bearing variances.
struct VarianceFactors {
  double range = 1.0;
  double bearing = 1.0;
};

// The inflation 1 + 2 fraction q / (1 - q) for a sighting dt_s after the previous one of its
// landmark (capped at 1e6, so a repeat at the same time carries practically nothing).
double CorrelationInflation(double fraction, double time_s, double dt_s);

// Per filter: when each landmark was last sighted. A value type; empty at the start of a run.
class SightingMemory {
 public:
  // The factors for a sighting of beacon `id` at time_s, and remembers it as the landmark's last.
  VarianceFactors Next(const SightingCorrelation& c, int id, double time_s);

 private:
  std::vector<std::pair<int, double>> last_;  // beacon id, time of its last sighting
};

}  // namespace mcb
