// `purkinje bench loop`: the Simbody arm and the cerebellar controller in the lockstep control
// loop on the circle task, each tick timed with the thread's CPU clock beside the wall clock,
// split into the arm's part (HAL read + write, which steps the simulation) and the controller's.
#pragma once

#include <string>

namespace purkinje::app {

struct BenchLoopOptions {
  std::string task_file;  // empty: config/tasks/circle.yaml
  double seconds = 10.0;  // simulated; whole trials of the task, the last one cut short
  bool json = false;
  std::string pipeline;   // the cerebellar `pipeline` parameter; empty: the task's
};

// Exit code: 0, 1 on a failure while running, 2 on a bad task or arm file.
int bench_loop(const BenchLoopOptions& options);

}  // namespace purkinje::app
