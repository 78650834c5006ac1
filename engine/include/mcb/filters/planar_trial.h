#pragma once
// Planar trials for the Monte Carlo runner: one trial runs a particle filter or the EKF over the
// run of a PlanarSource and reports every step (StepRecord) to the metrics and the trace.
//
// Per step: truth = the step's reference when the source has truth and reference_valid (else
// has_truth = false and the step is left out of the error metrics); estimate = the weighted
// mean (PF, circular mean for heading) or the EKF mean; sigma = sqrt(diag) of the particle
// covariance or of P; NEES over (x, y, heading), 3 dof; heading error wrapped into [-pi, pi).
// Lost rule (planar): the mean position error over the last 20 steps with truth exceeds 1.0 m;
// converged_step: the first step from which the error stays below 0.5 m to the end.
// Randomness: the filter draws from MakeStream(seed, trial, kFilter), its initial set from
// kInit; the source's world stream is its own.
#include <memory>

#include "mcb/filters/particle_filter.h"
#include "mcb/filters/planar_ekf.h"
#include "mcb/runner/trial.h"
#include "mcb/sim/planar_source.h"

namespace mcb {

LostRule PlanarLostRule();

std::shared_ptr<const TrialRunner> MakePlanarParticleTrialRunner(
    std::shared_ptr<const PlanarSource> source, const ParticleFilterParams& params);

std::shared_ptr<const TrialRunner> MakePlanarEkfTrialRunner(
    std::shared_ptr<const PlanarSource> source, const PlanarEkfParams& params);

}  // namespace mcb
