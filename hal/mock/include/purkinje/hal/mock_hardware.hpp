// A backend with no physics, after ros2_control's mock components: a position command
// becomes the position state (velocity by finite difference), a torque command the
// effort state. For tests and for dry runs of the loop and plugins.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "purkinje/hal_api/hardware_interface.hpp"

namespace purkinje::hal {

class MockHardware final : public HardwareInterface {
 public:
  // Off-RT. Throws ConfigError when dof exceeds kMaxJoints, the names do not
  // number dof, or period_s is not positive.
  MockHardware(std::size_t dof, std::vector<std::string> joint_names, JointVector effort_limit_nm,
               bool steps_time = true,
               std::vector<CommandMode> modes = {CommandMode::kPosition, CommandMode::kTorque},
               double period_s = 0.002);

  const char* name() const noexcept override { return "mock"; }
  std::size_t dof() const noexcept override { return dof_; }
  std::vector<std::string> joint_names() const override { return joint_names_; }
  JointVector effort_limit_nm() const noexcept override { return effort_limit_nm_; }
  bool supports(CommandMode mode) const noexcept override;
  bool steps_time() const noexcept override { return steps_time_; }

  Status read(JointState& state) noexcept override;
  // Fails on a mode not offered or a dof that is not the backend's; kNone is ignored.
  Status write(const JointCommand& command) noexcept override;

  // Off-RT, for tests: the state the next read() returns (its dof is forced to dof()).
  void set_state(const JointState& state) noexcept;
  const JointState& state() const noexcept { return state_; }
  // Off-RT, for tests: while set, read() returns Status::stale(kStaleMessage) and leaves its
  // argument alone, as a robot gone quiet would.
  void set_stale(bool stale) noexcept { stale_ = stale; }
  static constexpr const char* kStaleMessage = "mock hardware: stale state";
  const JointCommand& last_command() const noexcept { return last_command_; }
  std::uint64_t reads() const noexcept { return reads_; }
  std::uint64_t writes() const noexcept { return writes_; }
  // Backend time: advances one period per write.
  double time_s() const noexcept { return static_cast<double>(writes_) * period_s_; }

 private:
  std::size_t dof_;
  std::vector<std::string> joint_names_;
  JointVector effort_limit_nm_;
  bool steps_time_;
  bool supports_position_ = false;
  bool supports_torque_ = false;
  double period_s_;
  JointState state_;
  JointCommand last_command_;
  bool stale_ = false;
  std::uint64_t reads_ = 0;
  std::uint64_t writes_ = 0;
};

}  // namespace purkinje::hal
