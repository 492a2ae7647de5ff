// `purkinje run TASK.yaml`: composes the arm, the controller plugins and the loop, runs the
// task's trials and writes trials.csv, summary.json, telemetry.csv, the learned state and the
// plots into the output folder. The arm is simulated in-process or reached over DDS. Every
// checkpoint.every_trials trials the learned state goes to checkpoint/ (checkpoint.hpp), so
// `--resume DIR` continues a killed run from there. The steps: run_input.hpp,
// run_hardware.hpp, task_run.hpp.
#pragma once

#include <string>

#include "run/run_options.hpp"

namespace purkinje::app {

// Exit code: 0 done (or stopped by `ctl stop`), 1 failed on the way, 2 the input is wrong
// (exit_code.hpp), 130 interrupted (Ctrl-C). Errors go to stderr as one line.
int run_task(const RunOptions& options);

// Local time as 20261212-190300, for default output folder names.
std::string timestamp();

}  // namespace purkinje::app
