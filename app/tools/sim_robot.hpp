// `purkinje sim-robot`: the Simbody arm served over DDS as a robot would be, so the
// controller side (`run --hal dds`) can run in another process or on another host.
#pragma once

#include <optional>
#include <string>

#include "purkinje/hal/dds_config.hpp"
#include "purkinje/hal/dds_messages.hpp"
#include "purkinje/types/joint_types.hpp"

namespace purkinje::app {

struct SimRobotOptions {
  std::string dds_file;   // config/dds/*.yaml
  std::string arm_file;   // config/arm/*.yaml
  double seconds = 0.0;   // 0: until SIGINT/SIGTERM
  bool realtime = false;  // SCHED_FIFO and locked memory for the stepping thread
};

// A received baxter_core_msgs/JointCommand as the arm's command: joints matched by name
// (extra names ignored), the mode through the config's mode map. nullopt: not one the robot
// takes (a mode it lacks, a joint missing, sizes that differ, a non-finite value).
std::optional<JointCommand> to_joint_command(const hal::JointCommandMessage& message, const hal::DdsConfig& config);

// Exit code: 0 done (also after SIGINT/SIGTERM), 1 runtime failure, 2 configuration error.
int sim_robot(const SimRobotOptions& options);

}  // namespace purkinje::app
