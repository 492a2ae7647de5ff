// Configuration of the Cyclone DDS backend: topics, QoS, joint names and the command mode
// map. Defaults match a ROS 2 Baxter driver (rmw_cyclonedds): `rt/`-prefixed topics,
// reliable / volatile / keep-last 1.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "purkinje/types/joint_types.hpp"

namespace purkinje::hal {

// baxter_core_msgs/JointCommand mode constants (rosidl constants travel in no sample).
namespace baxter_mode {
inline constexpr std::int32_t kPosition = 1;
inline constexpr std::int32_t kVelocity = 2;
inline constexpr std::int32_t kTorque = 3;
inline constexpr std::int32_t kRawPosition = 4;
}  // namespace baxter_mode

struct DdsQos {
  enum class Reliability : std::uint8_t { kReliable, kBestEffort };
  enum class Durability : std::uint8_t { kVolatile, kTransientLocal };
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  std::int32_t history_depth = 1;  // keep-last depth
};

struct DdsConfig {
  std::uint32_t domain_id = 0;
  // DDS partition of both topics: only endpoints in the same partition match. Empty: the
  // default partition, the one ROS 2 (rmw_cyclonedds) uses. A name, not a pattern: no * or ?.
  std::string partition;
  std::string state_topic = "rt/robot/joint_states";
  std::string command_topic = "rt/robot/limb/left/joint_command";
  // The joints this arm controls, in the order of JointState/JointCommand entries; the
  // wire's order may differ (Baxter publishes head, both arms and grippers in one message).
  std::vector<std::string> joint_names;
  JointVector effort_limit_nm{};
  DdsQos qos;
  // read() reports stale state after this many consecutive reads without a fresh sample.
  std::uint32_t stale_after_ticks = 3;
  std::vector<CommandMode> modes = {CommandMode::kPosition, CommandMode::kTorque};
  // Command mode map: what goes into JointCommand.mode for each purkinje mode.
  std::int32_t position_mode_id = baxter_mode::kPosition;
  std::int32_t torque_mode_id = baxter_mode::kTorque;
  // The publisher thread polls the command ring at this interval: the RT thread must not
  // make the system call that waking a sleeping thread takes.
  double publish_poll_s = 50e-6;
};

// Off-RT. Throws ConfigError naming the field and the expected form.
void validate(const DdsConfig& config);

}  // namespace purkinje::hal
