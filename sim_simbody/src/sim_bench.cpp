#include "purkinje/sim/sim_bench.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "purkinje/sim/simbody_arm.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje::sim {

SimSpeed measure_sim_speed(const ArmConfig& config, double simulated_s, CommandMode mode) {
  if (mode != CommandMode::kTorque && mode != CommandMode::kPosition) {
    throw SimulationError("measure_sim_speed: mode must be torque or position");
  }
  SimbodyArm arm(config);
  JointState state;
  arm.read(state);
  const JointVector q0 = state.position_rad;
  const JointVector hold = arm.model().holding_torque_nm(q0);
  const auto steps = static_cast<long>(std::ceil(simulated_s / config.control_period_s));
  const std::uint64_t realizations_before = arm.realizations();
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) {
    if (!arm.write(bench_command(mode, arm.dof(), q0, hold, k, config.control_period_s))) {
      throw SimulationError("measure_sim_speed: write failed");
    }
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  SimSpeed speed;
  speed.real_time_factor = static_cast<double>(steps) * config.control_period_s / wall_s;
  speed.realizations_per_period = static_cast<double>(arm.realizations() - realizations_before) / steps;
  return speed;
}

JointCommand bench_command(CommandMode mode, std::size_t dof, const JointVector& q0, const JointVector& hold_nm,
                           long k, double period_s) {
  // 0.5 Hz, 0.1 rad / 2 N m: enough motion to exercise the springs, inside every limit.
  constexpr double kFrequency_hz = 0.5;
  const double wave = std::sin(2.0 * M_PI * kFrequency_hz * static_cast<double>(k) * period_s);
  JointCommand cmd;
  cmd.mode = mode;
  cmd.dof = dof;
  for (std::size_t j = 0; j < dof; ++j) {
    cmd.position_rad[j] = q0[j] + 0.1 * wave;
    cmd.torque_nm[j] = hold_nm[j] + 2.0 * wave;
  }
  return cmd;
}

}  // namespace purkinje::sim
