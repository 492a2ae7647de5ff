// Speed of the simulated arm, for `purkinje bench sim`.
#pragma once

#include "purkinje/joint_types.hpp"
#include "purkinje/sim/arm_config.hpp"

namespace purkinje::sim {

// Runs the arm for simulated_s under a simple command in `mode` (TORQUE: the holding
// torque plus a small sinusoid; POSITION: a slow sinusoid about the start pose) and
// returns simulated seconds per wall-clock second.
double measure_real_time_factor(const ArmConfig& config, double simulated_s, CommandMode mode);

}  // namespace purkinje::sim
