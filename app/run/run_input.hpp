// The first step of a run: what it plays. The options (for `--resume`, those the run was started
// with), the task with its overrides, the trajectory, the controller in charge, each trial's
// segment, and the trial it starts at (past the checkpoint's trials when resumed).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "config/task_config.hpp"
#include "run/checkpoint_resume.hpp"
#include "run/run_options.hpp"
#include "trial/trajectory.hpp"

namespace purkinje::app {

struct RunInput {
  RunOptions options;
  std::optional<ResumePoint> resume;
  TaskConfig task;  // the arm's initial position set to the first trial's start
  Trajectory trajectory;
  std::string controller_name;
  std::vector<std::uint32_t> segments;  // the segment each trial plays
  std::uint64_t first_trial = 0;

  // The first trial's first sample: where the arm starts.
  const JointReference& start() const { return trajectory.sample(segments[first_trial], 0); }
};

// Throws ConfigError (the task, its trajectory, --trials 0) or CheckpointError ("--resume: ...").
RunInput read_run_input(const RunOptions& requested);

}  // namespace purkinje::app
