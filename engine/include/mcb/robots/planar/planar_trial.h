#pragma once
// Planar trials for the Monte Carlo runner: one trial runs any PlanarEstimator (a built-in
// filter or a plugin, made per trial by a PlanarEstimatorFactory) over the run of a
// PlanarSource and reports every step (StepRecord) to the metrics and the trace.
//
// Per trial: the streams MakeStream(seed, trial, kFilter) and kInit are given to the factory
// (the source's world stream is its own); the scenario's prior is the first step's reference
// pose (its odometry pose when the reference is not valid there). Per step the estimator gets
// the step's commands, its odometry pose (kPose), dt since the previous step, its sightings
// (kPose, with range and bearing from the camera origin) and the run's own records.
// A step fails the trial (an error outcome with the message, never the job) when the estimator
// returns an error status, or a belief with a non-finite mean or covariance or a covariance that
// is not symmetric (to 1e-9 relative).
//
// Per step: truth = the step's reference when the source has truth and reference_valid (else
// has_truth = false and the step is left out of the error metrics); estimate = the belief's mean,
// sigma = sqrt(diag) of its covariance; NEES over (x, y, heading), 3 dof (when the covariance is
// positive definite); heading error wrapped into [-pi, pi). Lost rule: RobotLostRule(kPlanar)
// (estimator/robot_lost_rule.h). The bound: PlanarSource::Bound of the trial's run (simulated
// sources; planar_crlb.h), computed once per trial before the estimator runs, in every record.
#include <cstdint>
#include <memory>

#include "mcb/robots/planar/planar_estimator.h"
#include "mcb/robots/planar/particle_filter.h"
#include "mcb/robots/planar/planar_ekf.h"
#include "mcb/runner/trial.h"
#include "mcb/robots/planar/planar_source.h"

namespace mcb {

// cost_per_step: the runner's cost unit per step (the particle count of a particle filter, 1
// for a Gaussian filter); CostPerTrial() is it times the run's step count.
// laser_scans (precondition: the source has a laser): the estimator gets the simulated laser's
// scans (PlanarStepInput::laser_ranges): one at step 0 and at every step k whose scan index
// floor(t_k rate_hz) differs from step k - 1's, taken from the step's truth with that index as
// the scan number (laser_simulator.h: a pure function of (seed, trial, scan, beam)).
std::shared_ptr<const TrialRunner> MakePlanarTrialRunner(std::shared_ptr<const PlanarSource> source,
                                                         PlanarEstimatorFactory factory,
                                                         std::uint64_t cost_per_step,
                                                         bool laser_scans = false);

// The built-in filters (robots/planar/planar_pf_estimator.h, planar_ekf_estimator.h) in that runner.
// laser_field: the particle filter's likelihood field (needed when params.sensors uses the
// laser; then the trials give it the laser's scans).
std::shared_ptr<const TrialRunner> MakePlanarParticleTrialRunner(
    std::shared_ptr<const PlanarSource> source, const ParticleFilterParams& params,
    std::shared_ptr<const LikelihoodField> laser_field = nullptr);

std::shared_ptr<const TrialRunner> MakePlanarEkfTrialRunner(
    std::shared_ptr<const PlanarSource> source, const PlanarEkfParams& params);

}  // namespace mcb
