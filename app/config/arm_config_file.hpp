// config/arm/*.yaml -> sim::ArmConfig (the simulated series-elastic arm).
#pragma once

#include <string>

#include "purkinje/sim/arm_config.hpp"

namespace purkinje::app {

// Relative paths (urdf, dynamics) resolve against the file's folder. Throws ConfigError.
sim::ArmConfig load_arm_config(const std::string& path);

}  // namespace purkinje::app
