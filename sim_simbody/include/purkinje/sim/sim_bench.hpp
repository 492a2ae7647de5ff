// Speed of the simulated arm, for `purkinje bench sim`.
#pragma once

#include "purkinje/sim/arm_config.hpp"
#include "purkinje/types/joint_types.hpp"

namespace purkinje::sim {

struct SimSpeed {
  double real_time_factor = 0.0;         // simulated seconds per wall-clock second
  double realizations_per_period = 0.0;  // equations-of-motion evaluations per control period
};

// Runs the arm for simulated_s under a simple command in `mode` (TORQUE: the holding
// torque plus a small sinusoid; POSITION: a slow sinusoid about the start pose).
SimSpeed measure_sim_speed(const ArmConfig& config, double simulated_s, CommandMode mode);

}  // namespace purkinje::sim
