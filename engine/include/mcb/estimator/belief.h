#pragma once
// What every estimator returns per step, whatever the robot and wherever it comes from (a
// built-in filter or a plugin, include/mcbench/estimator_plugin.h): the belief's mean and
// covariance of the robot's state, plus optional diagnostics for the metrics and the trace.
// Rail: mean [x_m, v_mps or 0, 0], covariance(0, 0) = Var[x]; planar: [x_m, y_m, heading_rad]
// in the map frame. Units: m, m/s, rad.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include "mcb/core/random.h"
#include "mcb/stats/step_record.h"

namespace mcb {

struct Belief {
  std::array<double, 3> mean{0.0, 0.0, 0.0};
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  // Diagnostics; the defaults mean "not reported".
  int measurements_used = -1;
  int measurements_rejected = -1;
  double nis = std::numeric_limits<double>::quiet_NaN();  // sum of accepted v' S^-1 v
  int nis_dof = 0;
  double ess = std::numeric_limits<double>::quiet_NaN();  // particle filters
  std::int64_t particles = 0;                              // 0 for a Gaussian filter
  bool resampled = false;
  bool recovered = false;
};

// Copies the belief's diagnostics (measurement counts, NIS, particle-filter figures) into the
// step's record; "not reported" stays the record's default.
inline void CopyDiagnostics(const Belief& b, StepRecord* r) {
  r->measurements_used = std::max(0, b.measurements_used);
  r->measurements_rejected = std::max(0, b.measurements_rejected);
  if (b.nis_dof > 0) {
    r->nis = b.nis;
    r->nis_dof = b.nis_dof;
  }
  r->resampled = b.resampled;
  r->recovered = b.recovered;
  r->ess = b.ess;
  r->particles = b.particles;
}

// Per-step result of an estimator: ok, or the message that fails the trial (never the job).
struct StepStatus {
  bool ok = true;
  std::string message;
  static StepStatus Ok() { return {}; }
  static StepStatus Error(std::string m) { return {false, std::move(m)}; }
};

// An estimator made for one trial, or why it could not be made (fails that trial).
template <class Estimator>
struct MadeEstimator {
  std::unique_ptr<Estimator> estimator;
  std::string error;  // set when estimator is null
};

// The per-trial streams an estimator draws from: MakeStream(seed, trial, kFilter / kInit).
struct EstimatorStreams {
  Rng* filter = nullptr;
  Rng* init = nullptr;
  std::uint64_t trial = 0;
};

}  // namespace mcb
