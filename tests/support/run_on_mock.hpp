// A run's steps (app/run/task_run.hpp) in this process on the mock HAL, with the hold
// controller on the paper's circle: what the in-process run tests share.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "purkinje/hal/mock_hardware.hpp"
#include "run/run_hardware.hpp"
#include "run/run_input.hpp"
#include "run/task_run.hpp"

namespace purkinje::app::testing {

inline const std::string kCircleTask = std::string(PURKINJE_SOURCE_DIR) + "/config/tasks/circle.yaml";
// Baxter's joint torque limits (s0..w2), as its URDF gives them.
inline const JointVector kBaxterEffortNm = {50, 50, 50, 50, 15, 15, 15};

inline std::string text_of(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The mock with the task's joints, standing at the first trial's start.
inline hal::MockHardware mock_at_start(const RunInput& in, std::vector<CommandMode> modes = {CommandMode::kPosition,
                                                                                                CommandMode::kTorque}) {
  hal::MockHardware mock(in.trajectory.dof, in.task.arm.joints, kBaxterEffortNm, true, std::move(modes),
                         in.task.sample_period_s);
  JointState start;
  start.dof = in.trajectory.dof;
  start.position_rad = in.start().position_rad;
  mock.set_state(start);
  return mock;
}

inline RunOptions hold_on_circle(std::uint64_t trials, const std::filesystem::path& out) {
  RunOptions o;
  o.task_path = kCircleTask;
  o.controller = "hold";
  o.trials = trials;
  o.out_dir = out.string();
  return o;
}

// Checkpoints every 2 trials, and ends the run (as `ctl stop` does) after `stop_after` trials.
class EveryTwoTrials final : public RunHooks {
 public:
  explicit EveryTwoTrials(std::uint64_t stop_after) : stop_after_(stop_after) {}
  void adjust_task(TaskConfig& task) override { task.checkpoint_every_trials = 2; }
  bool after_trial(std::uint64_t trials_done, const RunTotals&) override { return trials_done < stop_after_; }

 private:
  std::uint64_t stop_after_;
};

// A run on its own mock, taken as far as its outputs (open_outputs): its folder held.
class OpenedRun {
 public:
  explicit OpenedRun(const RunOptions& options, std::vector<CommandMode> modes = {CommandMode::kPosition,
                                                                                  CommandMode::kTorque})
      : input_(read_run_input(options)),
        mock_(mock_at_start(input_, std::move(modes))),
        hardware_(given_hardware(mock_)),
        run_(std::move(input_), hardware_) {
    run_.open_outputs();
  }
  // The trials and the wrap-up; the run's exit code.
  int finish() {
    run_.run_trials();
    run_.finish();
    return run_.exit_code();
  }

 private:
  RunInput input_;  // moved into run_
  hal::MockHardware mock_;
  RunHardware hardware_;
  TaskRun run_;
};

// Every step of a run on the mock; returns the run's exit code (throws what a step throws).
inline int run_steps(const RunOptions& options, std::vector<CommandMode> modes = {CommandMode::kPosition,
                                                                                   CommandMode::kTorque}) {
  return OpenedRun(options, std::move(modes)).finish();
}

}  // namespace purkinje::app::testing
