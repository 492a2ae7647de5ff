// The run's safety around faults, stale state and fallbacks, apart from the trials: the command
// bounds every command obeys, the default fallback in the safest mode the arm offers, and the
// re-approach that ends a hold (the position ramp the run starts with).
#pragma once

#include <cstdint>
#include <string>

#include "config/dds_config_file.hpp"
#include "config/task_config.hpp"
#include "purkinje/loop/control_loop.hpp"
#include "run/run_summary.hpp"

namespace purkinje::app {

// The torque-rate bound of the task and, per joint, the URDF's <limit velocity> times the
// margin trajectories are allowed (kVelocityLimitRejectRatio) as the position-rate bound.
// Throws ConfigError naming the arm file when the URDF cannot be read.
CommandGuardConfig command_bounds(const TaskConfig& task);

// A task that names no fallback gets the safest one the arm offers: the loop's own hold at the
// measured pose, POSITION where the arm has it, else its torque hold (gravity-compensated, see
// make_gravity_hold); then true: the task's default `hold` plugin is still loaded, for
// `ctl switch hold`, but is not the fallback. Else (a torque-only arm and no model) `hold`.
bool use_hold_fallback(const TaskConfig& task, ControlLoop& loop);

// The position ramp from where the arm is to `target` (at most settings.max_speed_rad_s,
// then settings.settle_s of hold), with StartApproach in charge of the loop. Returns the
// loop's status; `ticks` gets the ticks it ran.
Status approach_pose(ControlLoop& loop, HardwareInterface& hardware, const ControllerConfig& config,
                     const JointVector& target, const ApproachSettings& settings, double period_s,
                     std::uint64_t& ticks);

// After a stale episode the loop holds where the arm was found: re-approach the trial's start
// and hand back to the controller that was in charge, recording a `reapproach` fault. The
// loop's observer and telemetry are off meanwhile, so the trial's scores and rows stay its own.
Status reapproach(ControlLoop& loop, HardwareInterface& hardware, const ControllerConfig& config,
                  const JointVector& start, const ApproachSettings& settings, double period_s, std::uint64_t trial,
                  RunTotals& totals, std::uint64_t& ticks);

// The faults of `trial` for its row in trials.csv: "kind>to" joined by ';' ("" when none).
std::string trial_faults(const RunTotals& totals, std::uint64_t trial);

}  // namespace purkinje::app
