#include "purkinje/loop/command_guard.hpp"

#include "purkinje/types/error.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace purkinje {

void CommandGuard::configure(const CommandGuardConfig& config, const HardwareInterface& hardware, double period_s) {
  if (!(std::isfinite(config.max_torque_rate_nm_s) && config.max_torque_rate_nm_s >= 0.0))
    throw ConfigError("command guard: max_torque_rate_nm_s: expected a number >= 0 (0: no limit), got " +
                                std::to_string(config.max_torque_rate_nm_s));
  config_ = config;
  dof_ = hardware.dof();
  effort_limit_nm_ = hardware.effort_limit_nm();
  supports_position_ = hardware.supports(CommandMode::kPosition);
  supports_torque_ = hardware.supports(CommandMode::kTorque);
  max_step_nm_ = config.max_torque_rate_nm_s * period_s;
  for (std::size_t j = 0; j < kMaxJoints; ++j) {
    const double rate = config.max_position_rate_rad_s[j];
    if (!(std::isfinite(rate) && rate >= 0.0))
      throw ConfigError("command guard: max_position_rate_rad_s[" + std::to_string(j) +
                                  "]: expected a number >= 0 (0: no limit), got " + std::to_string(rate));
    max_position_step_rad_[j] = rate * period_s;
  }
}

CommandFault CommandGuard::check(const JointCommand& command, const char*& reason) const noexcept {
  if (command.dof != dof_) {
    reason = "command dof differs from the hardware's";
    return CommandFault::kBadCommand;
  }
  if (command.mode == CommandMode::kPosition) {
    if (!supports_position_) {
      reason = "position command, but the hardware offers no position mode";
      return CommandFault::kBadCommand;
    }
    for (std::size_t j = 0; j < dof_; ++j)
      if (!std::isfinite(command.position_rad[j])) {
        reason = "non-finite position command";
        return CommandFault::kNonFinite;
      }
    return CommandFault::kNone;
  }
  if (command.mode != CommandMode::kTorque || !supports_torque_) {
    reason = command.mode == CommandMode::kTorque ? "torque command, but the hardware offers no torque mode"
                                                  : "command without a mode";
    return CommandFault::kBadCommand;
  }
  for (std::size_t j = 0; j < dof_; ++j) {
    const double tau = command.torque_nm[j];
    if (!std::isfinite(tau)) {
      reason = "non-finite torque command";
      return CommandFault::kNonFinite;
    }
    if (config_.check_effort_limit && effort_limit_nm_[j] > 0.0 && std::abs(tau) > effort_limit_nm_[j]) {
      reason = "torque beyond the joint's effort limit";
      return CommandFault::kOverEffort;
    }
  }
  return CommandFault::kNone;
}

void CommandGuard::limit_rate(JointCommand& command, const JointCommand& previous,
                              const JointState& state) const noexcept {
  if (command.mode == CommandMode::kPosition) {
    // After torque mode the arm is wherever the torque took it: step from there.
    const bool from_command = previous.mode == CommandMode::kPosition && previous.dof == command.dof;
    const JointVector& from_rad = from_command ? previous.position_rad : state.position_rad;
    for (std::size_t j = 0; j < command.dof; ++j) {
      const double step = max_position_step_rad_[j];
      if (step > 0.0 && std::isfinite(from_rad[j]))
        command.position_rad[j] = std::clamp(command.position_rad[j], from_rad[j] - step, from_rad[j] + step);
    }
    return;
  }
  if (max_step_nm_ <= 0.0 || command.mode != CommandMode::kTorque) return;
  // After position mode the backend's loop was producing the torque: continue from what the joint measured.
  const bool from_command = previous.mode == CommandMode::kTorque && previous.dof == command.dof;
  const JointVector& from_nm = from_command ? previous.torque_nm : state.effort_nm;
  for (std::size_t j = 0; j < command.dof; ++j) {
    // A broken torque sensor must not turn the limit into NaN bounds.
    const double from = std::isfinite(from_nm[j]) ? from_nm[j] : 0.0;
    command.torque_nm[j] = std::clamp(command.torque_nm[j], from - max_step_nm_, from + max_step_nm_);
  }
}

}  // namespace purkinje
