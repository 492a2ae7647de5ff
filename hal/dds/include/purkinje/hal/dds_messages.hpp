// Plain C++ mirrors of the wire types (idl/), for the robot side and tests: any content
// can be sent, including the malformed samples the controller side must reject.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace purkinje::hal {

// builtin_interfaces/Time + sensor_msgs/JointState.
struct JointStateMessage {
  std::int32_t stamp_sec = 0;
  std::uint32_t stamp_nanosec = 0;
  std::string frame_id;
  std::vector<std::string> name;
  std::vector<double> position;
  std::vector<double> velocity;
  std::vector<double> effort;
};

// baxter_core_msgs/JointCommand.
struct JointCommandMessage {
  std::int32_t mode = 0;
  std::vector<double> command;
  std::vector<std::string> names;
};

}  // namespace purkinje::hal
