#include "run/run_input.hpp"

#include "purkinje/types/error.hpp"
#include "trial/trial_order.hpp"

namespace purkinje::app {

namespace {

// The run record and last checkpoint of --resume's folder, named as the option.
ResumePoint resume_point(const std::string& run_dir) {
  try {
    return read_resume_point(run_dir);
  } catch (CheckpointError& e) {
    e.add_context("--resume");
    throw;
  }
}

}  // namespace

RunInput read_run_input(const RunOptions& requested) {
  RunInput in;
  in.options = requested;
  if (!requested.resume_dir.empty()) {
    in.resume = resume_point(requested.resume_dir);
    in.options = resumed_options(*in.resume, requested);
  }
  const RunOptions& o = in.options;
  TaskConfig& task = in.task;
  task = load_task(o.task_path);
  if (o.hooks != nullptr) o.hooks->adjust_task(task);
  if (o.trials) task.trials = *o.trials;
  if (o.seed) task.seed = *o.seed;
  in.trajectory = make_trajectory(task.position_path, task.velocity_path, task.sample_period_s,
                                  task.samples_per_trial, task.segments, task.arm.joints.size());
  check_joint_limits(in.trajectory, task);
  if (in.resume) {
    try {
      check_inputs_unchanged(*in.resume, task, requested.resume_dir);
    } catch (CheckpointError& e) {
      e.add_context("--resume");
      throw;
    }
  }
  if (task.trials == 0) throw ConfigError("--trials: expected a positive number of trials, got 0");
  in.controller_name = o.controller.empty() ? task.controller : o.controller;
  in.segments = trial_segments(task.order, task.segments, task.trials, task.seed);
  in.first_trial = in.resume ? in.resume->progress.trials_done : 0;
  const JointReference& start = in.start();
  task.arm.initial_position_rad.assign(start.position_rad.begin(), start.position_rad.begin() + in.trajectory.dof);
  return in;
}

}  // namespace purkinje::app
