#pragma once
// `mcbench trace`: the per-step record of one trial of one sweep point, as CSV, reproducing
// exactly what that trial did in the job (same streams, same point). Columns: step, time_s,
// has_truth, truth_<c>, est_<c>, sigma_<c> for the robot's state components (rail: x_m, v_mps;
// planar: x_m, y_m, heading_rad), position_error_m, heading_error_rad, nees, nees_dof, nis,
// nis_dof, used, rejected, resampled, recovered, ess, particles, bound_position_sigma_m,
// bound_heading_sigma_rad (the posterior Cramer-Rao bound, StepRecord; empty where there is none),
// then odom_<c>: the odometry
// alone, dead-reckoned from the first reference pose (planar: the odometry pose in the map frame;
// rail, which has no odometry sensor: the motion model's speed of the commands integrated;
// stats/step_record.h).
#include <cstdint>
#include <string>

#include "mcb/core/input_error.h"
#include "mcb/runner/job_spec.h"
#include "mcb/runner/trial_map.h"

namespace mcb {

// Fails when `point` or `trial` is outside the plan (the error names which and the range).
// map: when not null, receives the map the trial built (StepSink::OnMap; left empty when the
// point's filter builds none).
Expected<std::string> TraceTrial(const JobPlan& plan, std::size_t point, std::uint64_t trial,
                                 TrialMap* map = nullptr);

}  // namespace mcb
