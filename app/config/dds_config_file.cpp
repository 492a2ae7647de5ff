#include "config/dds_config_file.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "config/path_util.hpp"
#include "config/yaml_reader.hpp"

namespace purkinje::app {

namespace {

std::vector<std::string> names(YamlMap& m, const std::string& key) {
  const YAML::Node v = m.node(key);
  const std::string expected = "a list of 1 to " + std::to_string(kMaxJoints) + " joint names";
  if (!v.IsSequence() || v.size() == 0 || v.size() > kMaxJoints) m.fail(v, key, expected);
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
  c.domain_id = static_cast<std::uint32_t>(root.integer("domain_id", 0, 232));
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
  c.joint_names = names(root, "joint_names");
  const std::vector<double> limits = root.numbers("effort_limit_nm", c.joint_names.size(), 1e-3, 1e4);
  std::copy(limits.begin(), limits.end(), c.effort_limit_nm.begin());
  read_qos(root, c.qos);
  c.stale_after_ticks = static_cast<std::uint32_t>(root.integer("stale_after_ticks", c.stale_after_ticks, 1, 100000));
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

std::string apply_cyclonedds_uri(const DdsFile& file) {
  if (const char* env = std::getenv("CYCLONEDDS_URI"); env != nullptr && *env != '\0') return env;
  if (file.cyclonedds_uri.empty()) return "";
  setenv("CYCLONEDDS_URI", file.cyclonedds_uri.c_str(), 1);
  return file.cyclonedds_uri;
}

}  // namespace purkinje::app
