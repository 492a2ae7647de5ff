// `purkinje experiment sweep SWEEP.yaml`: a parameter study, each point and seed a stage (a
// child `purkinje run`, here or on a Slurm cluster), then SWEEP.md, sweep.csv and a figure per
// varied parameter from the stages' own trials.csv.
#pragma once

#include <string>

#include "experiment/experiment_command.hpp"

namespace CLI {
class App;
}

namespace purkinje::app {

struct SweepOptions {
  std::string sweep_file;
  std::string out_dir;  // empty: runs/sweep-<sweep file's name>-<timestamp>
  bool resume = false;  // run only the stages out_dir's stages.csv does not record as ok
  ExecutorOptions executor;
};

// 0 every stage ran; 1 a stage failed (the report is still written); 2 a bad sweep file (nothing
// ran); 130 interrupted.
int experiment_sweep(const SweepOptions& options);

// `experiment sweep` under `experiment`.
void add_sweep_command(CLI::App& experiment);

}  // namespace purkinje::app
