// The small sweeps the sweep tests run, and what they check in an output folder: the
// position controller (no learning, so a stage takes about a second), 3 trials per stage.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "program_runner.hpp"
#include "temp_dir.hpp"

namespace purkinje::app::testing {

// 2 points (command smoothing 0 and 0.1 s) x 2 seeds x 3 trials; the final window the last 2.
inline std::string small_sweep(const TempDir& dir, const std::string& smoothing_values = "[0.0, 0.1]") {
  return dir.write("small.yaml", std::string("task: ") + PURKINJE_SOURCE_DIR +
                                     "/config/tasks/circle.yaml\ncontroller: position\ntrials: 3\n"
                                     "final_window_trials: 2\nseeds: [1, 2]\nparameters:\n"
                                     "  - key: controllers.position.command_smoothing_s\n    values: " +
                                     smoothing_values + "\n");
}

// 2 points x 2 seeds x 3 trials with the test plugin `leaky`: point 0 keeps the RT contract,
// point 1 allocates 1 MiB a tick, so its stages fail in their run (the memory watchdog ends it,
// exit 1) where no check before the run could see it. The plugin is found on PURKINJE_PLUGIN_PATH,
// which the stages inherit (sbatch exports the environment by default).
inline std::string leaky_sweep(const TempDir& dir) {
  ::setenv("PURKINJE_PLUGIN_PATH", PURKINJE_TEST_APP_PLUGIN_DIR, 1);
  return dir.write("leaky.yaml", std::string("task: ") + PURKINJE_SOURCE_DIR +
                                     "/config/tasks/circle.yaml\ncontroller: leaky\ntrials: 3\n"
                                     "final_window_trials: 2\nseeds: [1, 2]\nparameters:\n"
                                     "  - key: controllers.leaky.leak_mib_per_update\n    values: [0, 1]\n");
}

inline const std::vector<std::string>& sweep_stages() {
  static const std::vector<std::string> names = {"point-0-seed-1", "point-0-seed-2", "point-1-seed-1", "point-1-seed-2"};
  return names;
}

// trials.csv without its timing column (tick_p99_us, the machine's, not the result's).
inline std::string results_without_timing(const std::filesystem::path& trials_csv) {
  std::string out;
  for (const std::string& row : lines_of(read_text(trials_csv))) {
    std::vector<std::string> cells;
    std::stringstream in(row);
    for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
    if (!cells.empty()) cells.pop_back();  // tick_p99_us, the last column (app/README.md)
    for (const std::string& c : cells) out += c + ",";
    out += "\n";
  }
  return out;
}

}  // namespace purkinje::app::testing
