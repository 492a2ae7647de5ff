// The sub-commands that need the simulator (built only with PURKINJE_BUILD_SIM=ON).
#pragma once

#include <string>
#include <vector>

namespace purkinje::app {

// Real-time factor of the simulated arm alone, torque and position mode, median of runs.
int bench_sim(const std::string& arm_file, double seconds, int runs, bool json);

// Inverse dynamics of the arm model against torques recorded on the real arm.
int validate_dynamics(const std::vector<std::string>& files, const std::string& urdf_path, bool assist_spring,
                      bool json);

}  // namespace purkinje::app
