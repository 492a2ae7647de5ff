// config/dds/*.yaml -> the DDS wire configuration plus what the program does with it: the
// Cyclone configuration to apply, the start-up wait, the approach to the start pose and
// the settings of `purkinje sim-robot`.
#pragma once

#include <optional>
#include <string>

#include "purkinje/hal/dds_config.hpp"

namespace purkinje::app {

// Before the first trial the controller side moves the arm to the trajectory's start.
struct ApproachSettings {
  double max_speed_rad_s = 0.5;
  double settle_s = 1.0;
};

struct SimRobotSettings {
  double rate_hz = 500.0;
  double command_timeout_s = 0.2;     // Baxter's: no command for this long -> hold position
  std::optional<bool> gravity_compensation;  // torque mode; absent: the arm file's
};

struct DdsFile {
  std::string file;
  hal::DdsConfig dds;
  std::string cyclonedds_uri;  // empty: $CYCLONEDDS_URI or Cyclone's default
  double wait_for_state_s = 10.0;
  ApproachSettings approach;
  SimRobotSettings sim_robot;
};

// Throws ConfigError naming file:line:col, the key and the expected form.
DdsFile load_dds_file(const std::string& path);

// Sets CYCLONEDDS_URI from the file when the environment has none; call before the
// process creates its first DDS entity. Returns the configuration in effect, for the record
// ("" when Cyclone runs on its defaults).
std::string apply_cyclonedds_uri(const DdsFile& file);

}  // namespace purkinje::app
