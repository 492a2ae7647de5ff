// The ROS 2 environment a node honours, read as rcl/rmw read it: ROS_DOMAIN_ID,
// ROS_AUTOMATIC_DISCOVERY_RANGE (Iron and later), ROS_LOCALHOST_ONLY (Humble; ignored when
// ROS_AUTOMATIC_DISCOVERY_RANGE is set) and ROS_STATIC_PEERS, and what they mean for Cyclone
// (the XML rmw_cyclonedds adds to $CYCLONEDDS_URI's). A config file's own key wins over each.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace purkinje::hal {

enum class DiscoveryRange : std::uint8_t { kSystemDefault, kSubnet, kLocalhost, kOff };

struct RosEnvironment {
  std::optional<std::uint32_t> domain_id;  // ROS_DOMAIN_ID, when set and not empty
  DiscoveryRange range = DiscoveryRange::kSystemDefault;
  std::vector<std::string> static_peers;   // ROS_STATIC_PEERS, ';'-separated
};

// Throws ConfigError naming the variable, its value and the expected form.
// `getenv` is std::getenv unless a test passes another.
RosEnvironment read_ros_environment(const std::function<const char*(const char*)>& getenv = {});

// "subnet", "localhost", "off", "system_default" (as ROS_AUTOMATIC_DISCOVERY_RANGE spells
// them, any case); nullopt for anything else.
std::optional<DiscoveryRange> parse_discovery_range(const std::string& text);
const char* to_string(DiscoveryRange range);

// Cyclone XML for the range and peers ("" when Cyclone's own configuration stands):
// localhost binds 127.0.0.1 and finds peers by unicast on it (lo has no multicast here);
// off allows no multicast and only the static peers. Throws ConfigError on a peer
// that is not a host name or an address.
std::string cyclone_discovery_fragment(DiscoveryRange range, const std::vector<std::string>& static_peers);

}  // namespace purkinje::hal
