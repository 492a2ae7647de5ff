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
  // How often the robot publishes its state (Baxter: about 100 Hz). stale_after_ticks must
  // outlast one state period of the loop's ticks (min_stale_after_ticks).
  double state_rate_hz = 500.0;

  // Baxter adds its own gravity and S1-spring compensation to every torque command unless
  // std_msgs/Empty arrives on this topic faster than 5 Hz. While true, and while the last
  // command sent is a torque command, the backend publishes it at gravity_suppression_rate_hz:
  // the controller then owns gravity (the cerebellum learns it). A position command (the
  // approach, the loop's hold) stops it, so the robot's compensation is back within 0.2 s.
  bool suppress_gravity_compensation = false;
  std::string gravity_suppression_topic = "rt/robot/limb/left/suppress_gravity_compensation";
  double gravity_suppression_rate_hz = 10.0;

  // The ROS 2 graph (ros_discovery_info): the node each end announces, so `ros2 node list`
  // and `ros2 node info` show it with its topics. An empty name announces nothing.
  std::string node_namespace = "/";
  std::string node_name = "purkinje_controller";       // DdsHardware
  std::string robot_node_name = "purkinje_sim_robot";  // DdsRobotEndpoint
  // Cyclone XML added after $CYCLONEDDS_URI's for this domain (ros_environment.hpp: what
  // ROS_LOCALHOST_ONLY and ROS_AUTOMATIC_DISCOVERY_RANGE ask for); empty: none.
  std::string cyclone_fragment;
  // std_msgs/Float64MultiArray topics for live plots (rqt_plot, PlotJuggler, Foxglove):
  // <prefix>tracking_error_rad and <prefix>command, published by DdsHardware::publish_live;
  // empty: none (config/dds/robot.yaml's default is rt/purkinje/).
  std::string live_topic_prefix;
};

// Off-RT. Throws ConfigError naming the field and the expected form.
void validate(const DdsConfig& config);

// Reads between two states when the loop runs at loop_rate_hz: a stale rule of fewer than
// this many reads trips between every two samples (100 Hz state, 500 Hz loop: 6).
std::uint32_t min_stale_after_ticks(double state_rate_hz, double loop_rate_hz);
// The default: three state periods (500 Hz state and loop: 3 ticks; 100 Hz state: 15).
std::uint32_t default_stale_after_ticks(double state_rate_hz, double loop_rate_hz);

}  // namespace purkinje::hal
