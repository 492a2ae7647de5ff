#include "config/dds_config_file.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "config/path_util.hpp"
#include "config/yaml_reader.hpp"
#include "purkinje/hal/ros_environment.hpp"
#include "purkinje/types/error.hpp"

namespace purkinje::app {

namespace {

std::vector<std::string> joint_list(YamlMap& m, const std::string& key, std::size_t most) {
  const YAML::Node v = m.node(key);
  const std::string expected = "a list of 1 to " + std::to_string(most) + " joint names";
  if (!v.IsSequence() || v.size() == 0 || v.size() > most) m.fail(v, key, expected);
  std::vector<std::string> out;
  for (const YAML::Node& item : v) {
    if (!item.IsScalar() || item.Scalar().empty()) m.fail(item, key, expected);
    for (const std::string& seen : out)
      if (seen == item.Scalar()) m.fail(item, key, "unique joint names");
    out.push_back(item.Scalar());
  }
  return out;
}

std::vector<CommandMode> modes(YamlMap& m, const std::string& key) {
  const YAML::Node v = m.optional_node(key);
  if (!v.IsDefined()) return {CommandMode::kPosition, CommandMode::kTorque};
  const std::string expected = "a list of position and/or torque";
  if (!v.IsSequence() || v.size() == 0) m.fail(v, key, expected);
  std::vector<CommandMode> out;
  for (const YAML::Node& item : v) {
    if (item.IsScalar() && item.Scalar() == "position")
      out.push_back(CommandMode::kPosition);
    else if (item.IsScalar() && item.Scalar() == "torque")
      out.push_back(CommandMode::kTorque);
    else
      m.fail(item, key, expected);
  }
  return out;
}

// domain_id, discovery_range, static_peers: the key, else the ROS 2 environment, else the default.
void read_ros_discovery(YamlMap& root, const hal::RosEnvironment& env, DdsFile& f) {
  hal::DdsConfig& c = f.dds;
  if (root.has("domain_id")) {
    c.domain_id = static_cast<std::uint32_t>(root.integer("domain_id", 0, 232));
    f.domain_source = "config";
  } else if (env.domain_id) {
    c.domain_id = *env.domain_id;
    f.domain_source = "ROS_DOMAIN_ID";
  }
  hal::DiscoveryRange range = env.range;
  if (root.has("discovery_range"))
    range = *hal::parse_discovery_range(
        root.choice("discovery_range", {"subnet", "localhost", "off", "system_default"}, "system_default"));
  std::vector<std::string> peers = env.static_peers;
  if (root.has("static_peers")) {
    const YAML::Node v = root.node("static_peers");
    if (!v.IsSequence()) root.fail(v, "static_peers", "a list of host names or addresses");
    peers.clear();
    for (const YAML::Node& item : v) peers.push_back(item.IsScalar() ? item.Scalar() : std::string());
  }
  try {
    c.cyclone_fragment = hal::cyclone_discovery_fragment(range, peers);
  } catch (const ConfigError& e) {
    root.fail(root.optional_node("static_peers"), "static_peers", e.what());
  }
  f.discovery_range = hal::to_string(range);
}

// Baxter's gravity suppression, the ROS 2 nodes announced, the live-plot topics.
void read_baxter_and_graph(YamlMap& root, DdsFile& f) {
  hal::DdsConfig& c = f.dds;
  if (root.has("suppress_gravity_compensation"))
    f.suppress_gravity_compensation = root.flag("suppress_gravity_compensation", false);
  c.gravity_suppression_topic = root.text("gravity_suppression_topic", c.gravity_suppression_topic);
  c.gravity_suppression_rate_hz = root.number("gravity_suppression_rate_hz", c.gravity_suppression_rate_hz, 5.01, 1000.0);
  c.node_namespace = root.text("node_namespace", c.node_namespace);
  c.node_name = root.text("node_name", c.node_name);
  c.robot_node_name = root.text("robot_node_name", c.robot_node_name);
  c.live_topic_prefix = "rt/purkinje/";
  if (std::optional<YamlMap> live = root.optional_map("live_topics")) {
    c.live_topic_prefix = live->text("prefix", c.live_topic_prefix);
    f.live_rate_hz = live->number("rate_hz", f.live_rate_hz, 0.1, 500.0);
    live->reject_unknown_keys();
  }
}

void read_qos(YamlMap& root, hal::DdsQos& qos) {
  std::optional<YamlMap> m = root.optional_map("qos");
  if (!m) return;
  qos.reliability = m->choice("reliability", {"reliable", "best_effort"}, "reliable") == "reliable"
                        ? hal::DdsQos::Reliability::kReliable
                        : hal::DdsQos::Reliability::kBestEffort;
  qos.durability = m->choice("durability", {"volatile", "transient_local"}, "volatile") == "volatile"
                       ? hal::DdsQos::Durability::kVolatile
                       : hal::DdsQos::Durability::kTransientLocal;
  qos.history_depth = static_cast<std::int32_t>(m->integer("history_depth", qos.history_depth, 1, 1000));
  m->reject_unknown_keys();
}

}  // namespace

DdsFile load_dds_file(const std::string& path) {
  YamlMap root(load_yaml_file(path), path);
  DdsFile f;
  f.file = path;
  hal::DdsConfig& c = f.dds;
  hal::RosEnvironment env;
  try {
    env = hal::read_ros_environment();
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("environment: ") + e.what() + " (or set the key in " + path + ")");
  }
  read_ros_discovery(root, env, f);
  if (root.has("cyclonedds_uri")) {
    const std::string uri = root.text("cyclonedds_uri");
    // Inline XML and URIs go to Cyclone as written; a plain path is this file's neighbour.
    const bool literal = uri.find("://") != std::string::npos || uri.front() == '<';
    const std::string resolved = literal ? uri : resolve_relative_to(path, uri);
    if (!literal && !is_existing_file(resolved))
      throw ConfigError(root.origin("cyclonedds_uri") + ": cyclonedds_uri: expected a Cyclone XML file, got '" +
                        resolved + "' (relative paths resolve against " + path + "'s folder)");
    f.cyclonedds_uri = literal ? uri : "file://" + std::filesystem::absolute(resolved).string();
  }
  c.state_topic = root.text("state_topic", c.state_topic);
  c.command_topic = root.text("command_topic", c.command_topic);
  c.partition = root.text("partition", c.partition);
  c.joint_names = joint_list(root, "joint_names", kMaxJoints);
  const std::vector<double> limits = root.numbers("effort_limit_nm", c.joint_names.size(), 1e-3, 1e4);
  std::copy(limits.begin(), limits.end(), c.effort_limit_nm.begin());
  read_qos(root, c.qos);
  c.state_rate_hz = root.number("state_rate_hz", c.state_rate_hz, 1.0, 10000.0);
  if (root.has("stale_after_ticks")) {
    f.stale_after_ticks_origin = root.origin("stale_after_ticks");
    f.stale_after_ticks = static_cast<std::uint32_t>(root.integer("stale_after_ticks", 1, 1, 100000));
  }
  // Provisional (a 500 Hz loop) until fit_to_loop knows the task's rate.
  c.stale_after_ticks = f.stale_after_ticks.value_or(hal::default_stale_after_ticks(c.state_rate_hz, 500.0));
  read_baxter_and_graph(root, f);
  f.wait_for_state_s = root.number("wait_for_state_s", f.wait_for_state_s, 0.0, 3600.0);
  c.modes = modes(root, "modes");
  c.position_mode_id = static_cast<std::int32_t>(root.integer("position_mode_id", c.position_mode_id, 0, 255));
  c.torque_mode_id = static_cast<std::int32_t>(root.integer("torque_mode_id", c.torque_mode_id, 0, 255));
  if (c.position_mode_id == c.torque_mode_id)
    root.fail(root.node("torque_mode_id"), "torque_mode_id", "a value other than position_mode_id");
  c.publish_poll_s = root.number("publish_poll_s", c.publish_poll_s, 1e-6, 0.01);
  if (std::optional<YamlMap> a = root.optional_map("approach")) {
    f.approach.max_speed_rad_s = a->number("max_speed_rad_s", f.approach.max_speed_rad_s, 0.01, 10.0);
    f.approach.settle_s = a->number("settle_s", f.approach.settle_s, 0.0, 60.0);
    a->reject_unknown_keys();
  }
  if (std::optional<YamlMap> s = root.optional_map("sim_robot")) {
    f.sim_robot.rate_hz = s->number("rate_hz", f.sim_robot.rate_hz, 1.0, 10000.0);
    f.sim_robot.command_timeout_s = s->number("command_timeout_s", f.sim_robot.command_timeout_s, 0.001, 60.0);
    if (s->has("gravity_compensation")) f.sim_robot.gravity_compensation = s->flag("gravity_compensation", false);
    if (s->has("published_joints")) {
      f.sim_robot.published_joints = joint_list(*s, "published_joints", 64);
      for (const std::string& joint : c.joint_names)
        if (std::find(f.sim_robot.published_joints.begin(), f.sim_robot.published_joints.end(), joint) ==
            f.sim_robot.published_joints.end())
          s->fail(s->node("published_joints"), "published_joints", "a list holding every joint of joint_names ('" +
                                                                          joint + "' is missing)");
    }
    s->reject_unknown_keys();
  }
  root.reject_unknown_keys();
  try {
    hal::validate(c);  // what the reader above cannot see; the message names the field
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": " + e.what());
  }
  return f;
}

void fit_to_loop(DdsFile& file, double loop_rate_hz, bool arm_compensates_gravity_in_torque_mode) {
  hal::DdsConfig& c = file.dds;
  const std::uint32_t least = hal::min_stale_after_ticks(c.state_rate_hz, loop_rate_hz);
  if (file.stale_after_ticks && *file.stale_after_ticks < least)
  {
    char why[160];
    std::snprintf(why, sizeof why, " (a %g Hz robot's state period in %g Hz loop ticks, plus one), got %u",
                  c.state_rate_hz, loop_rate_hz, *file.stale_after_ticks);
    throw ConfigError(file.stale_after_ticks_origin + ": stale_after_ticks: expected at least " + std::to_string(least) + why);
  }
  c.stale_after_ticks = file.stale_after_ticks.value_or(hal::default_stale_after_ticks(c.state_rate_hz, loop_rate_hz));
  c.suppress_gravity_compensation = file.suppress_gravity_compensation.value_or(!arm_compensates_gravity_in_torque_mode);
}

std::string apply_cyclonedds_uri(const DdsFile& file) {
  if (const char* env = std::getenv("CYCLONEDDS_URI"); env != nullptr && *env != '\0') return env;
  if (file.cyclonedds_uri.empty()) return "";
  setenv("CYCLONEDDS_URI", file.cyclonedds_uri.c_str(), 1);
  return file.cyclonedds_uri;
}

}  // namespace purkinje::app
