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
  // Baxter's own gravity + S1-spring compensation on torque commands (suppressed while
  // suppress_gravity_compensation is fed); absent: on, as Baxter. false: never (the paper's sim).
  std::optional<bool> gravity_compensation;
  // The joints each state names, in order (Baxter: head, both arms, grippers); the arm's
  // are measured, the others published at zero. Empty: the arm's joints only.
  std::vector<std::string> published_joints;
};

struct DdsFile {
  std::string file;
  hal::DdsConfig dds;
  std::string domain_source = "default";  // "config", "ROS_DOMAIN_ID" or "default" (0)
  std::string discovery_range = "system_default";  // as in effect, for the record
  // stale_after_ticks as written, with its file:line:col; absent: it follows state_rate_hz.
  std::optional<std::uint32_t> stale_after_ticks;
  std::string stale_after_ticks_origin;
  // suppress_gravity_compensation as written; absent: on when the arm file leaves gravity
  // to the controller (gravity_compensation_in_torque_mode: false), as the paper's runs.
  std::optional<bool> suppress_gravity_compensation;
  double live_rate_hz = 50.0;  // live-plot topics, published off the RT thread
  std::string cyclonedds_uri;  // empty: $CYCLONEDDS_URI or Cyclone's default
  double wait_for_state_s = 10.0;
  ApproachSettings approach;
  SimRobotSettings sim_robot;
};

// Throws ConfigError naming file:line:col, the key and the expected form. Keys left out fall
// back to the ROS 2 environment (ROS_DOMAIN_ID, ROS_AUTOMATIC_DISCOVERY_RANGE,
// ROS_LOCALHOST_ONLY, ROS_STATIC_PEERS), then to the defaults; a key given wins.
DdsFile load_dds_file(const std::string& path);

// What needs the task: stale_after_ticks against the loop rate (the default follows
// state_rate_hz; a value that would trip between two states is refused, naming its line)
// and the gravity suppression's default from the arm file. Throws ConfigError.
void fit_to_loop(DdsFile& file, double loop_rate_hz, bool arm_compensates_gravity_in_torque_mode);

// Sets CYCLONEDDS_URI from the file when the environment has none; call before the
// process creates its first DDS entity. Returns the configuration in effect, for the record
// ("" when Cyclone runs on its defaults).
std::string apply_cyclonedds_uri(const DdsFile& file);

}  // namespace purkinje::app
