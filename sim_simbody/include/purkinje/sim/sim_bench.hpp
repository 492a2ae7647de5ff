// Speed of the simulated arm, for `purkinje bench sim`.
#pragma once

#include <cstddef>

#include "purkinje/sim/arm_config.hpp"
#include "purkinje/types/joint_types.hpp"

namespace purkinje::sim {

struct SimSpeed {
  double real_time_factor = 0.0;         // simulated seconds per wall-clock second
  double realizations_per_period = 0.0;  // equations-of-motion evaluations per control period
};

// Runs the arm for simulated_s under bench_command in `mode`.
SimSpeed measure_sim_speed(const ArmConfig& config, double simulated_s, CommandMode mode);

// The bench's command for control period k, from the arm's start pose q0 and the model's
// holding torque there: TORQUE, the holding torque plus 2 N m at 0.5 Hz on every joint (open
// loop: the arm swings through up to 3 rad in 2 s); POSITION, q0 plus 0.1 rad at 0.5 Hz.
JointCommand bench_command(CommandMode mode, std::size_t dof, const JointVector& q0, const JointVector& hold_nm,
                           long k, double period_s);

}  // namespace purkinje::sim
