// The loop's last word on a command before HAL write: refuses what must never reach the
// arm (NaN/Inf, torque beyond the effort limit, a mode the hardware lacks) and limits the
// torque rate, as libfranka does, so no controller and no switch can make the torque jump.
//
// The bound: in torque mode every joint's torque moves at most
//   max_torque_step_nm = max_torque_rate_nm_s * period_s
// per tick from the torque of the previous tick, where the previous torque is the last
// torque command when the last command was in torque mode and otherwise (after position
// mode, or on the first tick) the measured joint torque, state.effort_nm. Position
// commands move each joint at most max_position_rate_rad_s[j] * period_s per tick from the
// last position command (after torque mode, or on the first tick: from the measured
// position), so no command, and no switch, asks the arm to jump.
#pragma once

#include <cstdint>

#include "purkinje/hal_api/hardware_interface.hpp"
#include "purkinje/types/joint_types.hpp"

namespace purkinje {

struct CommandGuardConfig {
  // N m/s per joint; 0 turns the rate limit off. libfranka's kMaxTorqueRate is 1000.
  double max_torque_rate_nm_s = 0.0;
  // Refuse a torque beyond the hardware's effort limit (joints whose limit is 0 are unchecked).
  bool check_effort_limit = true;
  // rad/s per joint; 0 leaves a joint unlimited. The app sets the URDF's <limit velocity>.
  JointVector max_position_rate_rad_s{};
};

enum class CommandFault : std::uint8_t { kNone, kNonFinite, kOverEffort, kBadCommand };

class CommandGuard {
 public:
  // Off-RT. Throws ConfigError naming the field on a negative or non-finite rate.
  void configure(const CommandGuardConfig& config, const HardwareInterface& hardware, double period_s);

  // RT. Why the command must not be written; `reason` gets a string literal.
  CommandFault check(const JointCommand& command, const char*& reason) const noexcept;
  // RT. Moves each torque at most max_torque_step_nm() from the previous tick's torque, each
  // position at most its max_position_rate_rad_s * period_s from the previous position.
  void limit_rate(JointCommand& command, const JointCommand& previous, const JointState& state) const noexcept;

  double max_torque_step_nm() const noexcept { return max_step_nm_; }
  const CommandGuardConfig& config() const noexcept { return config_; }

 private:
  CommandGuardConfig config_;
  std::size_t dof_ = 0;
  JointVector effort_limit_nm_{};
  bool supports_position_ = false;
  bool supports_torque_ = false;
  double max_step_nm_ = 0.0;  // 0: no limit
  JointVector max_position_step_rad_{};  // 0: no limit
};

}  // namespace purkinje
