#include "purkinje/hal/mock_hardware.hpp"

#include "purkinje/types/error.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace purkinje::hal {

MockHardware::MockHardware(std::size_t dof, std::vector<std::string> joint_names, JointVector effort_limit_nm,
                           bool steps_time, std::vector<CommandMode> modes, double period_s)
    : dof_(dof),
      joint_names_(std::move(joint_names)),
      effort_limit_nm_(effort_limit_nm),
      steps_time_(steps_time),
      period_s_(period_s) {
  if (dof_ == 0 || dof_ > kMaxJoints)
    throw ConfigError("mock hardware: dof: expected 1.." + std::to_string(kMaxJoints) + ", got " +
                                std::to_string(dof_));
  if (joint_names_.size() != dof_)
    throw ConfigError("mock hardware: joint_names: expected " + std::to_string(dof_) + " names, got " +
                                std::to_string(joint_names_.size()));
  if (!(std::isfinite(period_s_) && period_s_ > 0.0))
    throw ConfigError("mock hardware: period_s: expected a positive number, got " +
                                std::to_string(period_s_));
  for (CommandMode mode : modes) {
    supports_position_ |= mode == CommandMode::kPosition;
    supports_torque_ |= mode == CommandMode::kTorque;
  }
  state_.dof = dof_;
  last_command_.dof = dof_;
}

bool MockHardware::supports(CommandMode mode) const noexcept {
  switch (mode) {
    case CommandMode::kPosition: return supports_position_;
    case CommandMode::kTorque: return supports_torque_;
    case CommandMode::kNone: break;
  }
  return false;
}

Status MockHardware::read(JointState& state) noexcept {
  ++reads_;
  if (stale_) return Status::stale(kStaleMessage);
  state = state_;
  state.stamp_s = time_s();
  return Status::ok();
}

Status MockHardware::write(const JointCommand& command) noexcept {
  if (command.mode != CommandMode::kNone) {
    if (!supports(command.mode)) return Status::error("mock hardware: command mode not offered");
    if (command.dof != dof_) return Status::error("mock hardware: command dof differs from the backend's");
  }
  if (command.mode == CommandMode::kPosition) {
    for (std::size_t j = 0; j < dof_; ++j) {
      state_.velocity_rad_s[j] = (command.position_rad[j] - state_.position_rad[j]) / period_s_;
      state_.position_rad[j] = command.position_rad[j];
    }
  } else if (command.mode == CommandMode::kTorque) {
    for (std::size_t j = 0; j < dof_; ++j) state_.effort_nm[j] = command.torque_nm[j];
  }
  last_command_ = command;
  ++writes_;
  return Status::ok();
}

void MockHardware::set_state(const JointState& state) noexcept {
  state_ = state;
  state_.dof = dof_;
}

}  // namespace purkinje::hal
