#include "purkinje/hal/dds_config.hpp"

#include "purkinje/types/error.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace purkinje::hal {
namespace {

[[noreturn]] void fail(const std::string& field, const std::string& expected, const std::string& got) {
  throw ConfigError("dds config: " + field + ": expected " + expected + ", got " + got);
}

}  // namespace

void validate(const DdsConfig& config) {
  // Cyclone's domain ids stop below DDS_DOMAIN_DEFAULT (0xffffffff); ROS 2 uses 0..232.
  if (config.domain_id > 232) fail("domain_id", "0..232", std::to_string(config.domain_id));
  if (config.partition.find_first_of("*?[]\\") != std::string::npos)
    fail("partition", "a partition name without wildcards (* ? [ ] \\ would match other partitions)",
         "'" + config.partition + "'");
  if (config.state_topic.empty()) fail("state_topic", "a topic name (ROS 2: rt/<name>)", "an empty string");
  if (config.command_topic.empty()) fail("command_topic", "a topic name (ROS 2: rt/<name>)", "an empty string");
  const std::size_t dof = config.joint_names.size();
  if (dof == 0 || dof > kMaxJoints)
    fail("joint_names", "1.." + std::to_string(kMaxJoints) + " names", std::to_string(dof));
  for (std::size_t j = 0; j < dof; ++j) {
    if (config.joint_names[j].empty()) fail("joint_names[" + std::to_string(j) + "]", "a name", "an empty string");
    for (std::size_t k = 0; k < j; ++k)
      if (config.joint_names[k] == config.joint_names[j])
        fail("joint_names[" + std::to_string(j) + "]", "a unique name", "a repeat of '" + config.joint_names[j] + "'");
  }
  for (std::size_t j = 0; j < dof; ++j)
    if (!(std::isfinite(config.effort_limit_nm[j]) && config.effort_limit_nm[j] > 0.0))
      fail("effort_limit_nm[" + std::to_string(j) + "]", "a positive torque in N m",
           std::to_string(config.effort_limit_nm[j]));
  if (config.qos.history_depth < 1) fail("qos.history_depth", "at least 1", std::to_string(config.qos.history_depth));
  if (config.stale_after_ticks < 1) fail("stale_after_ticks", "at least 1", "0");
  if (config.modes.empty()) fail("modes", "position and/or torque", "none");
  for (CommandMode mode : config.modes)
    if (mode == CommandMode::kNone) fail("modes", "position and/or torque", "none");
  if (!(std::isfinite(config.state_rate_hz) && config.state_rate_hz >= 1.0 && config.state_rate_hz <= 10000.0))
    fail("state_rate_hz", "the robot's state rate in Hz, 1..10000", std::to_string(config.state_rate_hz));
  if (config.suppress_gravity_compensation) {
    if (config.gravity_suppression_topic.empty())
      fail("gravity_suppression_topic", "a topic name (ROS 2: rt/<name>)", "an empty string");
    // Baxter turns its compensation back on when the topic is quieter than 5 Hz.
    if (!(std::isfinite(config.gravity_suppression_rate_hz) && config.gravity_suppression_rate_hz > 5.0 &&
          config.gravity_suppression_rate_hz <= 1000.0))
      fail("gravity_suppression_rate_hz", "more than 5 Hz (Baxter's threshold), at most 1000",
           std::to_string(config.gravity_suppression_rate_hz));
  }
  if (!config.node_namespace.empty() && config.node_namespace.front() != '/')
    fail("node_namespace", "a ROS 2 namespace starting with /", "'" + config.node_namespace + "'");
  if (!(std::isfinite(config.publish_poll_s) && config.publish_poll_s > 0.0 && config.publish_poll_s < 0.1))
    fail("publish_poll_s", "a poll interval in seconds, 0 < s < 0.1", std::to_string(config.publish_poll_s));
}

std::uint32_t min_stale_after_ticks(double state_rate_hz, double loop_rate_hz) {
  return static_cast<std::uint32_t>(std::ceil(loop_rate_hz / state_rate_hz - 1e-9)) + 1;
}

std::uint32_t default_stale_after_ticks(double state_rate_hz, double loop_rate_hz) {
  return 3 * static_cast<std::uint32_t>(std::ceil(loop_rate_hz / state_rate_hz - 1e-9));
}

}  // namespace purkinje::hal
