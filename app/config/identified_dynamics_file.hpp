// config/arm/identified/*.yaml (written by `purkinje identify-dynamics`) -> sim::IdentifiedDynamics.
#pragma once

#include <string>

#include "purkinje/sim/arm_config.hpp"

namespace purkinje::app {

// For `arm`, whose file names it at `named_at` (file:line:col): the arm's joints, in its order,
// and the S1 assist spring it carries must be those the file was identified with. Throws
// ConfigError naming file:line:col, the key and the expected form.
sim::IdentifiedDynamics load_identified_dynamics(const std::string& path, const sim::ArmConfig& arm,
                                                 const std::string& named_at);

}  // namespace purkinje::app
