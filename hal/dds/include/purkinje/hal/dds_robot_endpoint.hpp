// The robot side of the wire: publishes sensor_msgs/JointState and receives
// baxter_core_msgs/JointCommand, so a process (a test, `purkinje sim-robot`) can stand in
// for the arm. Not for the RT thread: it allocates and locks.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>

#include "purkinje/hal/dds_config.hpp"
#include "purkinje/hal/dds_messages.hpp"

namespace purkinje::hal {

struct ReceivedCommand {
  JointCommandMessage message;
  std::uint64_t count = 0;  // commands received so far, this one included
  std::chrono::steady_clock::time_point received;
};

class DdsRobotEndpoint {
 public:
  // Throws ConfigError on a bad config, DdsError on a DDS failure.
  explicit DdsRobotEndpoint(DdsConfig config);
  ~DdsRobotEndpoint();
  DdsRobotEndpoint(const DdsRobotEndpoint&) = delete;
  DdsRobotEndpoint& operator=(const DdsRobotEndpoint&) = delete;

  // The config's joint names, with state.stamp_s split into sec/nanosec.
  void publish(const JointState& state);
  void publish(const JointStateMessage& message);

  // False before the first command.
  bool latest_command(ReceivedCommand& out) const;
  // Waits for a command with count > after_count; false on timeout.
  bool wait_for_command(std::uint64_t after_count, double timeout_s, ReceivedCommand& out) const;
  // Waits until a controller side matched both topics; false on timeout.
  bool wait_for_peer(double timeout_s) const;
  // True when std_msgs/Empty arrived on gravity_suppression_topic within the last within_s
  // (Baxter: 0.2 s, its 5 Hz threshold); `received` gets the count so far.
  bool gravity_suppressed(double within_s, std::uint64_t* received = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace purkinje::hal
