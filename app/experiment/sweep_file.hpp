// A sweep file (`purkinje experiment sweep SWEEP.yaml`): a base task and controller, the
// parameters to vary by their key path into the task (or, `arm.`, into its arm file), their
// values (lists or ranges, crossed or zipped), the seeds and the trials per point, and the
// cluster resources a stage asks for. Read strictly: every error names file:line:col and key.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

namespace purkinje::app {

struct SweepParameter {
  std::string key;                 // controllers.cerebellar.ltd_alpha, arm.sea.stiffness_scale, ...
  std::vector<YAML::Node> values;  // each a scalar or a list, as it goes into the task
  std::vector<std::string> labels; // each value as the report prints it
  std::string origin;              // file:line:col of the parameter's entry
};

// What each stage asks the cluster for (`--executor slurm`); empty / 0: the cluster's default.
struct SlurmResources {
  int cpus_per_stage = 1;
  std::string memory;                 // sbatch --mem: 4G, 500M
  std::string time_limit;             // sbatch --time: 01:00:00
  std::vector<std::string> options;   // further sbatch options, each one argument: --partition=short
  int max_running = 0;                // array throttle (--array=...%N); 0: no limit
};

struct SweepFile {
  std::string file;
  std::string task_file;     // absolute
  std::string controller;    // empty: the task's
  std::uint64_t trials = 0;  // per point and seed
  std::uint64_t final_window_trials = 0;  // the last trials the report's MAE averages
  std::vector<std::uint64_t> seeds;  // empty: the task's own seed, once
  bool zipped = false;       // false: every combination of the values (crossed)
  std::vector<SweepParameter> parameters;
  SlurmResources slurm;
};

// Throws ConfigError naming file:line:col, the key and the expected form; an empty product
// (a parameter with no values, zipped lists of different lengths) is one too.
SweepFile load_sweep(const std::string& path);

}  // namespace purkinje::app
